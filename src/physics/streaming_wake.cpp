#include "physics/streaming_wake.hpp"

#include <fmt/format.h>

#include <cmath>
#include <mutex>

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
                                      const streaming::StreamingTable& table) {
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
    s.mean = streaming::NormalisedStreaming(table.modes_at(eps, m2), table.eta_min(), table.eta_step());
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
  const streaming::PolarVelocity m = s.mean.at(rr / s.delta_m, c);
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

const StreamingSource& StreamingWake::source(double radius_m, double density, const EffectContext& ctx) const {
  const auto key = std::make_pair(radius_m, density);
  auto it = cache_.find(key);
  if (it == cache_.end())
    it = cache_.emplace(key, make_streaming_source(radius_m, density, ctx.gas, ctx.field, *params_.table)).first;
  return it->second;
}

void StreamingWake::accumulate(const EffectContext& ctx, EffectSums& sums) const {
  const Particles& p = ctx.particles;
  per_particle_.resize(p.size());
  for (std::size_t j = 0; j < p.size(); ++j) per_particle_[j] = &source(p.radius[j], p.density[j], ctx);
  const double omega_t = ctx.field.omega() * ctx.t_field, rc2 = params_.cutoff_m * params_.cutoff_m;
  std::uint64_t count = 0;
#pragma omp parallel for schedule(dynamic, 16) reduction(+ : count) if (p.size() > 256)
  for (std::size_t i = 0; i < p.size(); ++i) {
    Vec3 sum;
    ctx.neighbours.for_each_partner(i, [&](std::uint32_t j, const Vec3& shift) {
      const Vec3 r = p.position(i) - (p.position(j) + shift);
      if (rc2 > 0.0 && dot(r, r) > rc2) return;
      sum += streaming_wake_velocity(r, *per_particle_[j], omega_t, params_.first_order);
      ++count;
    });
    sums.wx[i] += sum.x; sums.wy[i] += sum.y; sums.wz[i] += sum.z;
  }
  sums.pair_evaluations += count;
}

}  // namespace sonodem
