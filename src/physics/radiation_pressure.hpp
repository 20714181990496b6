#pragma once
// Mutual radiation pressure (docs/model.md 6): the cycle-averaged force that the oscillating flow
// of particle n exerts on particle m. Two forms, each a small evaluator value type with the same
// shape (HOOMD-style), driven by one neighbour loop, RadiationPressure<Evaluator>:
//   strength(R, W) -> D [N], the complex source strength of a particle with slip amplitude W;
//   force(r, D_m, D_n) -> F on m [N], r = x_m - x_n [m].
// The slip amplitude is the lone-particle periodic state (Stokes), W = U0 (mu - 1), so the force
// depends only on the geometry and the sizes (docs/model.md 6.3).
#include <complex>
#include <memory>
#include <string_view>
#include <vector>

#include "physics/effect.hpp"

namespace sonodem {

// W / U0 = mu - 1, mu = 1 / (1 - i omega tau): the complex slip amplitude of a lone Stokes
// particle relative to the gas per unit gas velocity amplitude (time factor exp(-i omega t)).
std::complex<double> relative_oscillation(double omega_rad_s, double tau_s);

// Everything the evaluators need of the gas and the sound field.
struct RadiationMedium {
  double omega = 0.0;        // [rad/s]
  double gas_density = 0.0;  // rho_g [kg/m^3]
  double viscosity = 0.0;    // eta [Pa s]
  double k_acoustic = 0.0;   // k_a = omega / c [1/m]
  double delta = 0.0;        // viscous length sqrt(2 nu / omega) [m]
  static RadiationMedium make(const Gas& gas, double omega_rad_s);
};

// --- 6.2, the inviscid dipole-dipole form (Konig; Bjerknes) -----------------------------------
// K_mn = pi rho_g R_m^3 R_n^3 <W_m W_n>, <W_m W_n> = Re(W_m conj W_n) / 2          [N m^4]
// F on m = (3 K / r^4) [(5 cos^2 theta - 1) e_r - 2 cos theta e_x]                  [N]
double radiation_pressure_coupling(double gas_density, double r_m, double r_n, std::complex<double> w_m,
                                   std::complex<double> w_n);
Vec3 radiation_pressure_force(const Vec3& r, double coupling_k);

struct InviscidRadiation {
  static constexpr std::string_view kName = "inviscid";
  static constexpr bool kRowKernel = false;
  RadiationMedium medium;
  // D = -2 pi i omega rho_g R^3 W [N] (G = 0): 6.1's far field with these strengths is 6.2.
  std::complex<double> strength(double radius_m, std::complex<double> w_m_s) const;
  Vec3 force(const Vec3& r, std::complex<double> d_m, std::complex<double> d_n) const;
};

// --- 6.1, the viscous form (the paper's Eqs. 17-24, rebuilt) ----------------------------------
// D = G = 6 pi eta R W [N]; K = (1 + i)/delta; A = 3 / (8 pi omega^2 rho_g r^4); c = cos theta:
// f_r = A Re{conj(D_m)[D_n e^{i k_a r}((3c^2-1)(1 - i k_a r - k_a^2 r^2/3) - c^2 k_a^2 r^2 (1 - i k_a r)/3)
//                      - G_n e^{iKr}(3c^2-1)(1 - iKr - K^2 r^2/3)]}
// P   = A Re{conj(D_m)[D_n e^{i k_a r}(1 - i k_a r - k_a^2 r^2/3) - G_n e^{iKr}(1 - iKr - K^2r^2/2 + iK^3r^3/6)]}
// F on m = f_r e_r + 2 c P (c e_r - e_x)        (f_r > 0 repels; f_theta = P sin 2 theta)
struct ViscousRadiation {
  static constexpr std::string_view kName = "viscous";
  static constexpr bool kRowKernel = true;  // long rows go to radiation_viscous_kernel
  RadiationMedium medium;
  std::complex<double> strength(double radius_m, std::complex<double> w_m_s) const;
  Vec3 force(const Vec3& r, std::complex<double> d_m, std::complex<double> d_n) const;
};

// h(x) - 1 and q(x) - 1 with h(x) = e^x (1 - x + x^2/3), q(x) = e^x (1 - x + x^2/2 - x^3/6):
// the radial factors of 6.1 at x = i k r. Both start at x^2 and x^4: below |x| = 1 they are
// summed as series, because the direct form cancels to (r/delta)^4 at small separations.
std::complex<double> h_minus_one(std::complex<double> x);
std::complex<double> q_minus_one(std::complex<double> x);

// The neighbour loop shared by both forms: per-particle strengths once per evaluation, then a
// gather over each particle's partners in list order (thread-count independent).
template <class Evaluator>
class RadiationPressure final : public Effect {
 public:
  // cutoff_m: pairs farther apart are left out (the case's r_c; 0 = none). Volumes need it: their
  // neighbour lists also hold the pairs within the skin beyond r_c.
  RadiationPressure(Evaluator evaluator, double cutoff_m) : eval_(evaluator), cutoff_m_(cutoff_m) {}
  std::string_view name() const override { return Evaluator::kName; }
  void accumulate(const EffectContext& ctx, EffectSums& sums) const override;
  const Evaluator& evaluator() const { return eval_; }

 private:
  Evaluator eval_;
  double cutoff_m_;
  mutable std::vector<std::complex<double>> strength_;  // D_j [N], scratch
  mutable std::vector<double> strength_re_, strength_im_;  // the same for the row kernel
};

// The registered forms by name ("viscous", "inviscid"); nullptr for an unknown name.
std::unique_ptr<Effect> make_radiation_pressure(std::string_view model, const Gas& gas, double omega_rad_s,
                                                double cutoff_m);

}  // namespace sonodem
