#pragma once
// The pair kernel of the streaming wake (docs/model.md 5.2): the field of streaming_wake_velocity
// (the reference form, streaming_wake.hpp) from tables laid out for the neighbour loop, so that a
// pair costs a logarithm, one 64-byte table interval and a few dozen multiply-adds:
// - the mean part u_s = W Re N(rho, mu): N's even modes G_n and dG_n/deta on the table's eta grid
//   (eta = ln rho, rho = r/delta), one row per node, per source class: (density, radius bin of
//   kRadiusBin in ln R). The class holds the normalised field of the bin's centre; W Re is the
//   particle's own. The bin error is tested (Streaming kernel tests) and documented.
// - the first-order part u1, exact per source: with x = r/R = rho delta/R,
//     u_r1 = 2 mu [Re alpha + Re(beta T1(rho))] / rho^3,  v1 = [Re alpha + Re(beta T2(rho))] / rho^3,
//   alpha = S A (R/delta)^3 e^{-i omega t}, beta = S B (R/delta)^2 e^{-i omega t} (A, B of
//   streaming/unsteady_stokes.hpp), and two universal functions of rho alone (k x = (1 - i) rho):
//     T1 = rho (1 + q) e^{-(1-i) rho},  T2 = (1 - i) rho^2 (1 + q + q^2) e^{-(1-i) rho},  q = 1/((1-i) rho),
//   tabulated once (linear in eta, step 0.005); both tend to 1/(1 - i) as rho -> 0.
// v = u_theta / sin(theta); the wake vector is (u_r + v mu) e_r - v e_x, as in the reference form.
#include <complex>
#include <cstddef>
#include <cstdint>
#include <map>
#include <vector>

#include "core/aligned.hpp"
#include "core/neighbours.hpp"
#include "core/vec3.hpp"
#include "streaming/streaming_table.hpp"

namespace sonodem {

// Width of a source class in ln R: the normalised mean field of a particle is that of its bin's
// centre (|ln R - ln R_c| <= 0.0025).
inline constexpr double kRadiusBin = 0.005;

// The normalised mean field of one source class, rows k = 0 .. rows-1 at eta_min + k h:
// row k holds G_2, G_4, ..., then dG_2/deta, dG_4/deta, ... (2 * modes values).
struct MeanRows {
  int modes = 0, rows = 0;
  double eta_min = 0.0, h = 1.0, inv_h = 1.0, eta_end = 0.0;  // eta_end: last node (u_s = 0 beyond)
  std::vector<double> data;
};
MeanRows make_mean_rows(const streaming::NormalisedStreaming& ns, double eta_min, double h);

using CubicPool = AlignedVector<float>;  // 64-byte aligned: the kernel loads whole intervals

// The row kernel's form of a class: per interval k (eta_min + k h .. + h) the cubic
// n (n + 1) G_n(eta_min + (k + s) h) = c0 + c1 s + c2 s^2 + c3 s^3 of each mode n = 2, 4, 6, 8
// (the Hermite cubic of rows k and k + 1), 16 floats: c0 of the four modes, then c1, c2, c3. `rows` intervals (the last one
// zero, so that a class is 16 rows floats). Single precision: 6e-8 of the modes, against the
// table's own 2.5 % (docs/streaming.md, "The pair kernel").
inline constexpr int kCubicFloats = 16;
void append_cubic_rows(const MeanRows& m, CubicPool& pool);

// T1 and T2 (see above) on eta = ln rho in [kEtaLow, kEtaHigh]: 4 values per node (Re, Im of each).
class FirstOrderTable {
 public:
  FirstOrderTable();
  static const FirstOrderTable& instance();
  // T1, T2 at rho (the rho -> 0 limit below the table, 0 beyond it).
  void at(double eta, std::complex<double>& t1, std::complex<double>& t2) const;
  static std::complex<double> t1_exact(double rho);
  static std::complex<double> t2_exact(double rho);
  static constexpr double kEtaLow = -14.0, kEtaHigh = 3.8, kStep = 0.005;
  const double* values() const { return v_.data(); }
  // Single precision, 8 per node (32-byte aligned): T1, T2 at the node and their steps to the next.
  const float* values_float() const { return f_.data(); }
  std::int64_t nodes() const { return static_cast<std::int64_t>(v_.size() / 4); }

 private:
  std::vector<double> v_;
  AlignedVector<float> f_;
};

// What one source contributes, for one evaluation (time t).
struct StreamingSourceTerms {
  const MeanRows* mean = nullptr;  // null: no mean part (W = 0)
  double w_re_m_s = 0.0;           // W Re [m/s]
  double alpha_re = 0.0;           // Re alpha [m/s]
  double beta_re = 0.0, beta_im = 0.0;  // beta [m/s]
};

// Wake velocity [m/s] at r = x_i - x_j [m] from source terms s (inv_delta = 1/delta [1/m]).
Vec3 streaming_pair_velocity(const Vec3& r, const StreamingSourceTerms& s, double inv_delta, bool first_order);

}  // namespace sonodem

namespace sonodem {

// The row kernel (one particle i against its list entries kb .. ke-1, vectorised over partners):
// the same field as streaming_pair_velocity for tables of kRowModes even modes. Reads up to
// NeighbourList::kPadding entries past ke (masked off).
inline constexpr int kRowModes = 4;
struct StreamingRowData {
  PackedEntries entries{};  // the list's entries: partner index and periodic image
  // Per source j, 64-byte aligned: x, y, z [m], its class's offset in pool (a zero class for
  // W = 0), W Re, Re alpha, Re beta, Im beta [m/s].
  const double* records = nullptr;
  const float* pool = nullptr;  // append_cubic_rows of every class, one after another, 64-byte aligned
  int rows = 0;
  double eta_min = 0.0, inv_h = 1.0, h = 1.0;
  const FirstOrderTable* first = nullptr;  // null: u_s alone
  double inv_delta = 0.0, rc2 = 0.0;       // 1/delta [1/m], r_c^2 [m^2] (0: none)
};
std::uint64_t streaming_row(const StreamingRowData& d, double xi, double yi, double zi, std::int64_t kb, std::int64_t ke,
                            double* w);

}  // namespace sonodem
