#pragma once
// Mutual radiation pressure (MODEL.md section 6), inviscid dipole-dipole form: the period
// average of the interaction of the dipole flows of two spheres oscillating relative to the gas.
//
//   K   = pi rho_g R_m^3 R_n^3 <W_m W_n>,   <W_m W_n> = 0.5 Re(W_m conj W_n)
//   W   = A (mu - 1),  mu = 1 / (1 - i omega tau)   (lone Stokes particle, periodic state)
//   F on m = (3 K / r^4) [(5 cos^2 theta - 1) e_r - 2 cos theta e_x],  r = x_m - x_n
//
// Repulsive within 54.7 degrees of the acoustic axis, attractive side by side; F_nm = -F_mn.
// A viscous form (the paper's D and Gamma) would be another Effect behind the same interface.
#include <complex>
#include <vector>

#include "physics/effect.hpp"

namespace sonodem {

// Complex oscillation amplitude W / A of a lone Stokes particle relative to the gas.
std::complex<double> relative_oscillation(double omega_rad_s, double tau_s);

// Force on m [N] from n at r = x_m - x_n [m], with K [N m^4] the pair's coupling constant.
Vec3 radiation_pressure_force(const Vec3& r, double coupling_k);

// K [N m^4] of two particles; w_m, w_n the complex amplitudes W (in m/s).
double radiation_pressure_coupling(double gas_density, double r_m, double r_n, std::complex<double> w_m,
                                   std::complex<double> w_n);

class RadiationPressure final : public Effect {
 public:
  // cutoff_m: pairs farther apart are left out (the case's r_c; 0 = none). Needed in volumes,
  // where the neighbour list also holds the pairs within the skin beyond r_c.
  explicit RadiationPressure(double cutoff_m = 0.0) : cutoff_m_(cutoff_m) {}
  std::string_view name() const override { return "radiation_pressure"; }
  void accumulate(const EffectContext& ctx, EffectSums& sums) const override;

 private:
  double cutoff_m_;
};

}  // namespace sonodem
