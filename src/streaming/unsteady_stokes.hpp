#pragma once
// First-order field u1: the unsteady Stokes flow past a fixed sphere in the oscillating stream
// U(t) = Re(U0 exp(-i t)) (Landau and Lifshitz, Fluid Mechanics, section 24; docs/model.md 5.2).
// Dimensionless as in sphere_flow.hpp with T0 = 1/omega: radius 1, nu = 1/M2, viscous length
// delta = sqrt(2/M2), k = (1 - i)/delta. Stream function psi = f(r) sin^2(theta),
//   f(r) = U0 r^2 / 2 + A / r + B h(r),  h(r) = (1 + 1/(k r)) exp(-k r),  E_1^2 h = k^2 h,
// with A and B from no slip (f(1) = f'(1) = 0). zeta = E^2 psi = B k^2 h(r) sin^2(theta).
// Force on the sphere over 6 pi eta R: (2/9)(2 zeta_1(1) - zeta_1'(1)), which equals
//   U (1 + 1/delta) + (1/delta + 2/(3 delta^2)) dU/dt
// (LL's drag 6 pi eta R (1 + R/delta) u + 3 pi R^2 sqrt(2 eta rho/omega)(1 + 2R/(9 delta)) du/dt
// plus the pressure-gradient force rho V dU/dt of the oscillating stream on a fixed sphere).
#include <complex>

namespace sonodem::streaming {

class UnsteadyStokes {
 public:
  using cd = std::complex<double>;
  UnsteadyStokes() : UnsteadyStokes(1.0, {1.0, 0.0}) {}
  UnsteadyStokes(double m2, cd u0);

  cd f(double r) const;            // complex amplitude of the total f(r)
  cd f_r(double r) const;          // df/dr
  cd disturbance(double r) const;  // f - U0 r^2 / 2
  cd disturbance_r(double r) const;  // its derivative
  void disturbance_and_derivative(double r, cd& d, cd& d_r) const;  // both, one exponential
  cd zeta(double r) const;         // zeta_1(r)
  cd zeta_r(double r) const;
  cd force_over_6pi_eta_r() const; // from the wall vorticity
  cd force_landau_lifshitz() const; // LL's closed form (an independent check of the above)
  double delta() const { return delta_; }
  cd a() const { return a_; }  // the dipole coefficient A (per unit U0)
  cd b() const { return b_; }  // the coefficient B of h(r)

 private:
  cd h(double r) const;
  cd h_r(double r) const;
  double m2_, delta_;
  cd u0_, k_, a_, b_;
};

}  // namespace sonodem::streaming
