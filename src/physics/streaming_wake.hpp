#pragma once
// The streaming wake (docs/model.md 5.2, `wake.model = "streaming"`): the exact flow of sphere j in
// the oscillating stream, to second order, felt at i (r = x_i - x_j, theta from e_x):
//   w_ij(t) = u1_j(r, t) + u_s,j(r)
// - u1: the unsteady Stokes disturbance (streaming/unsteady_stokes.hpp) of j's lone-particle
//   periodic slip S_j = (1 - mu_j) U_a (gas relative to j; mu_j = 1/(1 - i omega tau_j), U_a the
//   complex amplitude of u_ac = Re(U_a exp(-i omega t))): u1 = Re[S_j D(r) exp(-i omega t)], with
//   D the disturbance per unit stream amplitude, psi_D = (A R^3/r + B R^2 h(r)) sin^2(theta).
// - u_s: the period-averaged (steady streaming) field, u_s = W_j Re_j N(r/delta, cos theta), from
//   the shipped table (streaming/streaming_table.hpp), W_j = |S_j|, Re_j = 2 W_j R_j / nu.
// Summed like the quasi-steady wake: first-order superposition, cutoff r_c, periodic images.
#include <complex>
#include <map>
#include <vector>
#include <memory>
#include <string>

#include "physics/effect.hpp"
#include "physics/streaming_wake_kernel.hpp"
#include "streaming/streaming_table.hpp"
#include "streaming/unsteady_stokes.hpp"

namespace sonodem {

struct StreamingWakeParams {
  double cutoff_m = 0.0;      // r_c [m]; 0 = none
  bool first_order = true;    // include u1 (the oscillating part); u_s alone when false
  std::shared_ptr<const streaming::StreamingTable> table;
};

// What the field of one source needs, per radius and acoustic field (cached).
struct StreamingSource {
  double radius_m = 0.0, delta_m = 0.0;
  double w_re_m_s = 0.0;                 // W Re [m/s]: the scale of u_s
  std::complex<double> slip;             // S [m/s], gas relative to the particle
  streaming::NormalisedStreaming mean;   // u_s / (W Re) at r/delta
  streaming::UnsteadyStokes first;       // D per unit stream amplitude (R = 1, T0 = 1/omega)
};

// with_mean = false leaves `mean` empty (the interpolation of the table's modes is the costly part;
// the pair kernel takes the mean field from the source's class instead). The range check is made
// either way.
StreamingSource make_streaming_source(double radius_m, double density_kg_m3, const Gas& gas, const AcousticField& field,
                                      const streaming::StreamingTable& table, bool with_mean = true);

// Wake velocity [m/s] at r = x_i - x_j [m] and time t [s] (omega t is the acoustic phase).
Vec3 streaming_wake_velocity(const Vec3& r, const StreamingSource& s, double omega_t, bool first_order);

// The effect: sums streaming_pair_velocity (streaming_wake_kernel.hpp) over the neighbour list.
class StreamingWake final : public Effect {
 public:
  explicit StreamingWake(StreamingWakeParams p) : params_(std::move(p)) {}
  std::string_view name() const override { return "streaming_wake"; }
  void accumulate(const EffectContext& ctx, EffectSums& sums) const override;

 private:
  // Per particle, what does not change with time: kept while its radius and density stay.
  struct Source {
    double radius_m = -1.0, density = -1.0;
    double w_re_m_s = 0.0;
    std::complex<double> slip, a_scaled, b_scaled;  // S [m/s]; A (R/delta)^3, B (R/delta)^2
    const MeanRows* mean = nullptr;                 // its class (null: W = 0)
    std::int64_t offset = 0;                        // the class's rows in pool_ (0: the zero class)
  };
  struct Class {
    MeanRows rows;
    std::int64_t offset = 0;
  };
  Source make_source(double radius_m, double density, const EffectContext& ctx) const;
  const Class& class_of(double radius_m, double density, const EffectContext& ctx) const;
  void update_sources(const EffectContext& ctx) const;
  StreamingWakeParams params_;
  mutable std::map<std::pair<double, long>, Class> classes_;  // (density, radius bin)
  mutable CubicPool pool_;                                    // every class's cubic rows, after a zero class
  mutable std::vector<Source> sources_;
  mutable std::vector<StreamingSourceTerms> terms_;
  mutable AlignedVector<double> records_;  // StreamingRowData::records, 8 per particle
};

// The table shipped with the sources (data/streaming_table.csv), loaded once.
std::shared_ptr<const streaming::StreamingTable> default_streaming_table();

}  // namespace sonodem
