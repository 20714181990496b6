#include "physics/streaming_wake.hpp"

#include <fmt/format.h>

#include <climits>
#include <cmath>
#include <mutex>
#include <stdexcept>

#include "io/case_def.hpp"

namespace sonodem {

std::shared_ptr<const streaming::StreamingTable> default_streaming_table() {
  static std::once_flag once;
  static std::shared_ptr<const streaming::StreamingTable> table;
  std::call_once(once, [] {
    table = std::make_shared<const streaming::StreamingTable>(
        streaming::StreamingTable::load(SONODEM_DATA_DIR "/streaming_table.csv"));
  });
  return table;
}

// docs/model.md 5.2: the source of sphere j from its lone-particle slip S_j = (1 - mu_j) U_a [m/s],
// with eps = |S_j|/(omega R_j), M2 = omega R_j^2/nu, delta = sqrt(2 nu/omega) [m] and the scale
// W Re [m/s] of the table's normalised mean field.
StreamingSource make_streaming_source(double radius_m, double density_kg_m3, const Gas& gas, const AcousticField& field,
                                      const streaming::StreamingTable& table, bool with_mean) {
  using cd = std::complex<double>;
  const double omega = field.omega(), nu = gas.kinematic_viscosity();
  const double tau = relaxation_time(radius_m, density_kg_m3, gas);
  // u_ac = A sin(omega t + phi0) = Re(U_a exp(-i omega t)), U_a = i A exp(-i phi0).
  const cd ua = cd(0.0, field.amplitude()) * std::exp(cd(0.0, -field.phase()));
  const cd mu = 1.0 / cd(1.0, -omega * tau);
  StreamingSource s;
  s.radius_m = radius_m;
  s.slip = (1.0 - mu) * ua;
  const double w = std::abs(s.slip);
  const double eps = w / (omega * radius_m), m2 = omega * radius_m * radius_m / nu;
  s.delta_m = std::sqrt(2.0 * nu / omega);
  s.w_re_m_s = w * 2.0 * w * radius_m / nu;
  if (w > 0.0) {
    if (!table.covers(eps, m2))
      throw ConfigError(fmt::format(
          "wake.model = \"streaming\": a particle of radius {:.3g} um (eps = W/(omega R) = {:.3g}, M2 = omega R^2/nu = "
          "{:.3g}) is outside the streaming table (eps {}..{}, M2 {:.3g}..{:.3g}); extend it with `sonodem streaming-table`",
          radius_m * 1e6, eps, m2, table.eps().front(), table.eps().back(), table.m2().front(), table.m2().back()));
    if (with_mean) s.mean = streaming::NormalisedStreaming(table.modes_at(eps, m2), table.eta_min(), table.eta_step());
  }
  s.first = streaming::UnsteadyStokes(m2, {1.0, 0.0});
  return s;
}

// docs/model.md 5.2: w = u_s(r) + u1(r, t) [m/s] at r = x_i - x_j [m] and phase omega t [rad].
Vec3 streaming_wake_velocity(const Vec3& r, const StreamingSource& s, double omega_t, bool first_order) {
  const double rr = norm(r);
  if (rr == 0.0 || s.w_re_m_s == 0.0) return {};
  const Vec3 e_r = r / rr;
  const double c = e_r.x;  // cos theta from e_x
  // Both parts as u_r e_r + v (c e_r - e_x), v = u_theta / sin(theta): no division by sin.
  const streaming::PolarVelocity m = s.mean.axial(rr / s.delta_m, c);
  double u_r = s.w_re_m_s * m.u_r, v = s.w_re_m_s * m.u_theta;
  if (first_order) {
    const double x = rr / s.radius_m;  // psi_D = D(x) sin^2: u_r = 2 c D / x^2, v = -D'(x) / x
    const std::complex<double> amp = s.slip * std::exp(std::complex<double>(0.0, -omega_t));
    std::complex<double> d, d_r;
    s.first.disturbance_and_derivative(x, d, d_r);
    u_r += std::real(amp * d) * 2.0 * c / (x * x);
    v -= std::real(amp * d_r) / x;
  }
  return (u_r + v * c) * e_r - Vec3{v, 0.0, 0.0};
}

// The normalised mean field of the class (density, radius bin) of a source: built once, its rows
// appended to the pool the row kernel reads.
const StreamingWake::Class& StreamingWake::class_of(double radius_m, double density, const EffectContext& ctx) const {
  const streaming::StreamingTable& table = *params_.table;
  if (pool_.empty()) pool_.assign(static_cast<std::size_t>(kCubicFloats * table.eta_points()), 0.0f);
  const long bin = std::lround(std::log(radius_m) / kRadiusBin);
  const auto key = std::make_pair(density, bin);
  auto it = classes_.find(key);
  if (it == classes_.end()) {
    const double centre_m = std::exp(kRadiusBin * static_cast<double>(bin));
    const StreamingSource c = make_streaming_source(centre_m, density, ctx.gas, ctx.field, table);
    Class k{make_mean_rows(c.mean, table.eta_min(), table.eta_step()), static_cast<std::int64_t>(pool_.size())};
    append_cubic_rows(k.rows, pool_);
    // The row kernel holds offsets into the pool as 32-bit integers (millions of classes).
    if (pool_.size() > static_cast<std::size_t>(INT32_MAX))
      throw std::runtime_error(fmt::format("the streaming wake's table of {} size classes exceeds 2^31 values", classes_.size() + 1));
    it = classes_.emplace(key, std::move(k)).first;
  }
  return it->second;
}

StreamingWake::Source StreamingWake::make_source(double radius_m, double density, const EffectContext& ctx) const {
  const StreamingSource s = make_streaming_source(radius_m, density, ctx.gas, ctx.field, *params_.table, false);
  Source out;
  out.radius_m = radius_m;
  out.density = density;
  out.w_re_m_s = s.w_re_m_s;
  out.slip = s.slip;
  const double r_over_delta = radius_m / s.delta_m;
  out.a_scaled = s.first.a() * (r_over_delta * r_over_delta * r_over_delta);
  out.b_scaled = s.first.b() * (r_over_delta * r_over_delta);
  if (s.w_re_m_s > 0.0) {
    const Class& c = class_of(radius_m, density, ctx);
    out.mean = &c.rows;
    out.offset = c.offset;
  }
  return out;
}

// The time-dependent source terms of every particle at the phase omega t_field.
void StreamingWake::update_sources(const EffectContext& ctx) const {
  const Particles& p = ctx.particles;
  const std::size_t n = p.size();
  sources_.resize(n); terms_.resize(n);
  records_.resize(8 * n);
  double* rec = records_.data();
  const std::complex<double> phase = std::exp(std::complex<double>(0.0, -ctx.field.omega() * ctx.t_field));
  for_each_source(ctx, [&](std::size_t j) {
    Source& s = sources_[j];
    if (s.radius_m != p.radius[j] || s.density != p.density[j]) s = make_source(p.radius[j], p.density[j], ctx);
    const std::complex<double> amp = s.slip * phase, alpha = amp * s.a_scaled, beta = amp * s.b_scaled;
    terms_[j] = {s.mean, s.w_re_m_s, alpha.real(), beta.real(), beta.imag()};
    double* r = rec + 8 * j;
    r[0] = p.x[j]; r[1] = p.y[j]; r[2] = p.z[j]; r[3] = static_cast<double>(s.offset);
    r[4] = s.w_re_m_s; r[5] = alpha.real(); r[6] = beta.real(); r[7] = beta.imag();
  });
}

// docs/model.md 5.2: the wake of every partner j at i, u_s + u1 [m/s], at the phase omega t_field.
void StreamingWake::accumulate(const EffectContext& ctx, EffectSums& sums) const {
  const Particles& p = ctx.particles;
  update_sources(ctx);
  const streaming::StreamingTable& table = *params_.table;
  const double inv_delta = 1.0 / std::sqrt(2.0 * ctx.gas.kinematic_viscosity() / ctx.field.omega());
  const double rc2 = params_.cutoff_m * params_.cutoff_m;
  const bool first = params_.first_order, rows_kernel = table.even_modes() == kRowModes;
  const NeighbourList& nl = ctx.neighbours;
  const StreamingRowData d{nl.packed(), records_.data(), pool_.data(), table.eta_points(), table.eta_min(), 1.0 / table.eta_step(), table.eta_step(),
                           first ? &FirstOrderTable::instance() : nullptr, inv_delta, rc2};
  std::uint64_t count = 0;
#pragma omp parallel for schedule(dynamic, 16) reduction(+ : count) if (p.size() > 256)
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!ctx.evaluates(i)) continue;
    double w[3] = {0.0, 0.0, 0.0};
    if (rows_kernel) {
      count += streaming_row(d, p.x[i], p.y[i], p.z[i], nl.begin(i), nl.end(i), w);
    } else {  // other mode counts: the scalar form, entry by entry
      const Vec3 xi = p.position(i);
      nl.for_each_partner(i, [&](std::uint32_t j, const Vec3& shift) {
        const Vec3 r = xi - (p.position(j) + shift);
        if (rc2 > 0.0 && dot(r, r) > rc2) return;
        const Vec3 u = streaming_pair_velocity(r, terms_[j], inv_delta, first);
        w[0] += u.x; w[1] += u.y; w[2] += u.z;
        ++count;
      });
    }
    sums.wx[i] += w[0]; sums.wy[i] += w[1]; sums.wz[i] += w[2];
  }
  sums.pair_evaluations += count;
}

}  // namespace sonodem
