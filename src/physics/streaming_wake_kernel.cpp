#include "physics/streaming_wake_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "core/neighbours.hpp"
#include "physics/streaming_avx512.hpp"

namespace sonodem {

using cd = std::complex<double>;

MeanRows make_mean_rows(const streaming::NormalisedStreaming& ns, double eta_min, double h) {
  const Eigen::MatrixXd& g = ns.modes();
  const Eigen::MatrixXd& gp = ns.mode_derivatives();
  MeanRows m;
  m.modes = static_cast<int>(g.cols());
  m.rows = static_cast<int>(g.rows());
  m.eta_min = eta_min;
  m.h = h;
  m.inv_h = 1.0 / h;
  m.eta_end = eta_min + h * (m.rows - 1);
  m.data.resize(static_cast<std::size_t>(2 * m.modes * m.rows));
  for (int k = 0; k < m.rows; ++k)
    for (int e = 0; e < m.modes; ++e) {
      m.data[static_cast<std::size_t>(2 * m.modes * k + e)] = g(k, e);
      m.data[static_cast<std::size_t>(2 * m.modes * k + m.modes + e)] = gp(k, e);
    }
  return m;
}

// The Hermite cubic between rows k and k + 1 (values g = n (n + 1) G_n, derivatives q in eta, step
// h) in powers of the fraction s: c0 = g0, c1 = h q0, c2 = 3 (g1 - g0) - h (2 q0 + q1), c3 = 2 (g0 - g1) + h (q0 + q1).
void append_cubic_rows(const MeanRows& m, CubicPool& pool) {
  static_assert(kCubicFloats == 4 * kRowModes);
  const std::size_t start = pool.size(), w = static_cast<std::size_t>(2 * m.modes);
  pool.resize(start + static_cast<std::size_t>(kCubicFloats) * static_cast<std::size_t>(m.rows), 0.0f);
  if (m.modes != kRowModes) return;  // only the row kernel reads the pool
  for (int k = 0; k + 1 < m.rows; ++k) {
    const double* r0 = m.data.data() + w * static_cast<std::size_t>(k);
    const double* r1 = r0 + w;
    float* c = pool.data() + start + static_cast<std::size_t>(kCubicFloats) * static_cast<std::size_t>(k);
    for (int e = 0; e < kRowModes; ++e) {
      const double n = 2.0 * (e + 1), f = n * (n + 1.0);
      const double g0 = f * r0[e], g1 = f * r1[e], q0 = f * m.h * r0[kRowModes + e], q1 = f * m.h * r1[kRowModes + e];
      c[e] = static_cast<float>(g0);
      c[kRowModes + e] = static_cast<float>(q0);
      c[2 * kRowModes + e] = static_cast<float>(3.0 * (g1 - g0) - 2.0 * q0 - q1);
      c[3 * kRowModes + e] = static_cast<float>(2.0 * (g0 - g1) + q0 + q1);
    }
  }
}

// docs/model.md 5.2, first-order part: T1 = rho (1 + q) E, T2 = (1 - i) rho^2 (1 + q + q^2) E,
// E = exp(-(1 - i) rho), q = 1/((1 - i) rho) (dimensionless).
cd FirstOrderTable::t1_exact(double rho) {
  const cd k(1.0, -1.0), q = 1.0 / (k * rho);
  return rho * (1.0 + q) * std::exp(-k * rho);
}
cd FirstOrderTable::t2_exact(double rho) {
  const cd k(1.0, -1.0), q = 1.0 / (k * rho);
  return k * rho * rho * (1.0 + q + q * q) * std::exp(-k * rho);
}

FirstOrderTable::FirstOrderTable() {
  const int nodes = static_cast<int>(std::lround((kEtaHigh - kEtaLow) / kStep)) + 1;
  v_.resize(4 * static_cast<std::size_t>(nodes));
  for (int k = 0; k < nodes; ++k) {
    const double rho = std::exp(kEtaLow + kStep * k);
    const cd a = t1_exact(rho), b = t2_exact(rho);
    v_[4 * k] = a.real(); v_[4 * k + 1] = a.imag(); v_[4 * k + 2] = b.real(); v_[4 * k + 3] = b.imag();
  }
  f_.assign(2 * v_.size(), 0.0f);  // the last node's steps stay 0
  for (std::size_t k = 0; k < static_cast<std::size_t>(nodes); ++k)
    for (std::size_t e = 0; e < 4; ++e) {
      f_[8 * k + e] = static_cast<float>(v_[4 * k + e]);
      if (k + 1 < static_cast<std::size_t>(nodes)) f_[8 * k + 4 + e] = static_cast<float>(v_[4 * (k + 1) + e] - v_[4 * k + e]);
    }
}

const FirstOrderTable& FirstOrderTable::instance() {
  static const FirstOrderTable table;
  return table;
}

void FirstOrderTable::at(double eta, cd& t1, cd& t2) const {
  const double x = (eta - kEtaLow) * (1.0 / kStep);
  if (x <= 0.0) { t1 = t2 = cd(0.5, 0.5); return; }  // 1/(1 - i)
  const auto k = static_cast<std::size_t>(x);
  if (4 * (k + 1) + 3 >= v_.size()) { t1 = t2 = cd(); return; }
  const double s = x - static_cast<double>(k), u = 1.0 - s;
  const double* a = v_.data() + 4 * k;
  t1 = cd(u * a[0] + s * a[4], u * a[1] + s * a[5]);
  t2 = cd(u * a[2] + s * a[6], u * a[3] + s * a[7]);
}

namespace {
// Normalised mean field (u_r, v = u_theta / sin) / (W Re) at eta = ln rho and mu = cos theta:
// cubic Hermite in eta between rows, as NormalisedStreaming::axial.
// Legendre recursion P_n = a_n mu P_{n-1} - b_n P_{n-2}: a_n = (2n - 1)/n, b_n = (n - 1)/n.
constexpr int kMaxLegendre = 32;
struct LegendreCoefficients {
  double a[kMaxLegendre + 1]{}, b[kMaxLegendre + 1]{};
  constexpr LegendreCoefficients() {
    for (int n = 1; n <= kMaxLegendre; ++n) { a[n] = (2.0 * n - 1.0) / n; b[n] = (n - 1.0) / n; }
  }
};
constexpr LegendreCoefficients kLegendre;

void mean_axial(const MeanRows& m, double eta, double inv_rho2, double mu, double& u_r, double& v) {
  const double x = (eta - m.eta_min) * m.inv_h;
  if (x < 0.0 || eta >= m.eta_end) return;
  const int k = std::min(static_cast<int>(x), m.rows - 2), w = 2 * m.modes;
  const double s = x - k, s2 = s * s, s3 = s2 * s, h = m.h;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = (s3 - 2 * s2 + s) * h, h01 = -2 * s3 + 3 * s2, h11 = (s3 - s2) * h;
  const double d00 = (6 * s2 - 6 * s) * m.inv_h, d10 = 3 * s2 - 4 * s + 1, d01 = -d00, d11 = 3 * s2 - 2 * s;
  const double* r0 = m.data.data() + static_cast<std::size_t>(w) * k;
  const double* r1 = r0 + w;
  // Legendre P_n and P_n' by recursion (P_n' = n P_{n-1} + mu P_{n-1}'), taking the even n.
  double p0 = 1.0, p1 = mu, dp1 = 1.0, sr = 0.0, st = 0.0;
  for (int n = 2; n <= 2 * m.modes; ++n) {
    const double p = kLegendre.a[n] * mu * p1 - kLegendre.b[n] * p0, dp = n * p1 + mu * dp1;
    p0 = p1; p1 = p; dp1 = dp;
    if (n % 2 != 0) continue;
    const int e = n / 2 - 1;
    const double g0 = r0[e], g1 = r1[e], q0 = r0[m.modes + e], q1 = r1[m.modes + e];
    sr += (h00 * g0 + h10 * q0 + h01 * g1 + h11 * q1) * (n * (n + 1.0)) * p;
    st += (d00 * g0 + d10 * q0 + d01 * g1 + d11 * q1) * dp;
  }
  u_r = sr * inv_rho2;
  v = -st * inv_rho2;
}
}  // namespace

// docs/model.md 5.2: w = u_s + u1 [m/s] at r = x_i - x_j [m].
Vec3 streaming_pair_velocity(const Vec3& r, const StreamingSourceTerms& s, double inv_delta, bool first_order) {
  const double r2 = dot(r, r);
  if (r2 == 0.0) return {};
  const double rr = std::sqrt(r2), inv_rr = 1.0 / rr, mu = r.x * inv_rr, rho = rr * inv_delta, eta = std::log(rho);
  const double inv_rho = inv_rr / inv_delta, inv_rho2 = inv_rho * inv_rho;
  double u_r = 0.0, v = 0.0;
  if (s.mean != nullptr) {
    mean_axial(*s.mean, eta, inv_rho2, mu, u_r, v);
    u_r *= s.w_re_m_s;
    v *= s.w_re_m_s;
  }
  if (first_order) {
    cd t1, t2;
    FirstOrderTable::instance().at(eta, t1, t2);
    const double inv3 = inv_rho2 * inv_rho;
    u_r += 2.0 * mu * (s.alpha_re + s.beta_re * t1.real() - s.beta_im * t1.imag()) * inv3;
    v += (s.alpha_re + s.beta_re * t2.real() - s.beta_im * t2.imag()) * inv3;
  }
  return ((u_r + v * mu) * inv_rr) * r - Vec3{v, 0.0, 0.0};
}

}  // namespace sonodem

namespace sonodem {

#ifndef SONODEM_STREAMING_AVX512  // else streaming_row_avx512.cpp
// docs/model.md 5.2, the row form of streaming_pair_velocity: explicit P_n, P_n' (n = 2, 4, 6, 8,
// in m = mu^2) instead of the recursion, masks instead of branches.
std::uint64_t streaming_row(const StreamingRowData& d, double xi, double yi, double zi, std::int64_t kb, std::int64_t ke,
                            double* w) {
  static_assert(kRowModes == 4, "the explicit Legendre polynomials below are for n = 2, 4, 6, 8");
  const PackedEntries& pe = d.entries;
  const std::uint32_t* __restrict word = pe.word;
  const double* __restrict shift_of = pe.shift_of;
  const int bx = pe.image_shift, by = bx + pe.image_bits, bz = by + pe.image_bits;
  const double* __restrict rec = d.records;
  const float* __restrict pool = d.pool;
  const FirstOrderTable& first = d.first != nullptr ? *d.first : FirstOrderTable::instance();
  const double* __restrict ft = first.values();
  const double fo = d.first != nullptr ? 1.0 : 0.0;  // 0: u_s alone
  const double f_low = FirstOrderTable::kEtaLow, f_inv = 1.0 / FirstOrderTable::kStep;
  const double f_top = static_cast<double>(first.nodes() - 1) - 1e-9;
  const double rc2 = d.rc2 > 0.0 ? d.rc2 : 1e300, inv_delta = d.inv_delta, eta_min = d.eta_min, inv_h = d.inv_h;
  const double top = static_cast<double>(d.rows - 1);
  double wx = 0.0, wy = 0.0, wz = 0.0;
  std::uint64_t count = 0;
  const std::int64_t kv = NeighbourList::padded_end(kb, ke);
#pragma omp simd reduction(+ : wx, wy, wz, count) simdlen(8)
  for (std::int64_t q = kb; q < kv; ++q) {
    const std::uint32_t wq = word[q], j = wq & pe.index_mask;
    const double* src = rec + 8 * static_cast<std::size_t>(j);
    const double dx = xi - src[0] - shift_of[(wq >> bx) & pe.field_mask];
    const double dy = yi - src[1] - shift_of[(wq >> by) & pe.field_mask];
    const double dz = zi - src[2] - shift_of[(wq >> bz) & pe.field_mask];
    const double r2_raw = dx * dx + dy * dy + dz * dz;
    const bool inside = (q < ke) & (r2_raw <= rc2) & (r2_raw > 0.0);
    const double r2 = inside ? r2_raw : 1.0;
    const double rr = std::sqrt(r2), inv_rr = 1.0 / rr, mu = dx * inv_rr;
    const double inv_rho = inv_rr / inv_delta, inv_rho2 = inv_rho * inv_rho, eta = std::log(rr * inv_delta);
    // Mean part: the cubic of interval k of the source's class (append_cubic_rows) and its
    // derivative in s, by Horner's rule.
    const double x = (eta - eta_min) * inv_h;
    const bool in_mean = (x >= 0.0) & (x < top);
    const double xc = in_mean ? x : 0.0;
    const std::int64_t k = static_cast<std::int64_t>(xc);
    const double s = xc - static_cast<double>(k);
    const float* c = pool + static_cast<std::int64_t>(src[3]) + kCubicFloats * k;
    // G_n and s-derivatives of the four modes (written out: an inner loop would stop vectorisation).
#define SONODEM_CUBIC(e)                                                                  \
  const double b2##e = c[2 * kRowModes + e] + s * c[3 * kRowModes + e], d2##e = c[3 * kRowModes + e]; \
  const double b1##e = c[kRowModes + e] + s * b2##e, d1##e = b2##e + s * d2##e;               \
  const double g##e = c[e] + s * b1##e, gd##e = b1##e + s * d1##e;
    SONODEM_CUBIC(0) SONODEM_CUBIC(1) SONODEM_CUBIC(2) SONODEM_CUBIC(3)
#undef SONODEM_CUBIC
    const double m = mu * mu;
    const double p2 = 1.5 * m - 0.5, p4 = ((35.0 * m - 30.0) * m + 3.0) * 0.125;
    const double p6 = (((231.0 * m - 315.0) * m + 105.0) * m - 5.0) * 0.0625;
    const double p8 = ((((6435.0 * m - 12012.0) * m + 6930.0) * m - 1260.0) * m + 35.0) * 0.0078125;
    const double dp2 = 3.0 * mu, dp4 = mu * (35.0 * m - 15.0) * 0.5;
    const double dp6 = mu * ((693.0 * m - 630.0) * m + 105.0) * 0.125;
    const double dp8 = mu * (((6435.0 * m - 9009.0) * m + 3465.0) * m - 315.0) * 0.0625;
    // The pool holds n (n + 1) G_n; d/deta = (d/ds) / h.
    const double sr = g0 * p2 + g1 * p4 + g2 * p6 + g3 * p8;
    const double st = (gd0 * dp2 / 6.0 + gd1 * dp4 / 20.0 + gd2 * dp6 / 42.0 + gd3 * dp8 / 72.0) * inv_h;
    const double scale = in_mean ? src[4] * inv_rho2 : 0.0;
    double u_r = scale * sr, v = -scale * st;
    // First-order part: T1, T2 linear in eta (clamped: the rho -> 0 limit below, ~0 above).
    const double xf0 = (eta - f_low) * f_inv;
    const double xf = std::min(std::max(xf0, 0.0), f_top);
    const std::int64_t kf = static_cast<std::int64_t>(xf);
    const double sf = xf - static_cast<double>(kf), uf = 1.0 - sf;
    const double* t = ft + 4 * kf;
    const double t1r = uf * t[0] + sf * t[4], t1i = uf * t[1] + sf * t[5];
    const double t2r = uf * t[2] + sf * t[6], t2i = uf * t[3] + sf * t[7];
    const double inv3 = fo * inv_rho2 * inv_rho, a = src[5], b_r = src[6], b_i = src[7];
    u_r += 2.0 * mu * (a + b_r * t1r - b_i * t1i) * inv3;
    v += (a + b_r * t2r - b_i * t2i) * inv3;
    const double in = static_cast<double>(inside);  // (a select here stops if-conversion in GCC 12)
    const double radial = in * (u_r + v * mu) * inv_rr;
    wx += radial * dx - in * v;
    wy += radial * dy;
    wz += radial * dz;
    count += inside ? 1u : 0u;
  }
  w[0] = wx; w[1] = wy; w[2] = wz;
  return count;
}

#endif

}  // namespace sonodem
