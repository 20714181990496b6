#include "physics/radiation_pressure.hpp"

namespace sonodem {

// MODEL.md 6: W / A = mu - 1 with mu = 1 / (1 - i omega tau) (dimensionless).
std::complex<double> relative_oscillation(double omega_rad_s, double tau_s) {
  const std::complex<double> mu = 1.0 / std::complex<double>(1.0, -omega_rad_s * tau_s);
  return mu - 1.0;
}

double radiation_pressure_coupling(double gas_density, double r_m, double r_n, std::complex<double> w_m,
                                   std::complex<double> w_n) {
  const double mean_product = 0.5 * std::real(w_m * std::conj(w_n));  // <W_m . W_n> [m^2/s^2]
  return kPi * gas_density * r_m * r_m * r_m * r_n * r_n * r_n * mean_product;
}

// MODEL.md 6: F = (3K/r^4)[(5 cos^2 theta - 1) e_r - 2 cos theta e_x] [N], r [m], K [N m^4].
Vec3 radiation_pressure_force(const Vec3& r, double coupling_k) {
  const double rr = norm(r);
  const double c = r.x / rr;  // cos theta, theta from the acoustic axis e_x
  const double scale = 3.0 * coupling_k / (rr * rr * rr * rr);
  return scale * ((5.0 * c * c - 1.0) / rr * r - Vec3{2.0 * c, 0.0, 0.0});
}

void RadiationPressure::accumulate(const EffectContext& ctx, EffectSums& sums) const {
  const Particles& p = ctx.particles;
  const double omega = ctx.field.omega(), amplitude = ctx.field.amplitude();
  std::vector<std::complex<double>> w(p.size());
  for (std::size_t i = 0; i < p.size(); ++i)
    w[i] = amplitude * relative_oscillation(omega, relaxation_time(p.radius[i], p.density[i], ctx.gas));
  for (std::size_t m = 0; m < p.size(); ++m) {
    Vec3 f;
    ctx.neighbours.for_each_partner(m, [&](std::uint32_t n, const Vec3& shift) {
      const Vec3 r = p.position(m) - (p.position(n) + shift);
      if (cutoff_m_ > 0.0 && dot(r, r) > cutoff_m_ * cutoff_m_) return;
      const double k = radiation_pressure_coupling(ctx.gas.density, p.radius[m], p.radius[n], w[m], w[n]);
      f += radiation_pressure_force(r, k);
    });
    sums.fx[m] += f.x; sums.fy[m] += f.y; sums.fz[m] += f.z;
  }
}

}  // namespace sonodem
