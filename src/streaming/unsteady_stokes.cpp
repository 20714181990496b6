#include "streaming/unsteady_stokes.hpp"

#include <cmath>

namespace sonodem::streaming {

UnsteadyStokes::UnsteadyStokes(double m2, cd u0) : m2_(m2), delta_(std::sqrt(2.0 / m2)), u0_(u0) {
  k_ = cd(1.0, -1.0) / delta_;
  // f(1) = 0: U0/2 + A + B h(1) = 0; f'(1) = 0: U0 - A + B h'(1) = 0.
  b_ = -1.5 * u0_ / (h(1.0) + h_r(1.0));
  a_ = u0_ + b_ * h_r(1.0);
}

UnsteadyStokes::cd UnsteadyStokes::h(double r) const { return (1.0 + 1.0 / (k_ * r)) * std::exp(-k_ * r); }
UnsteadyStokes::cd UnsteadyStokes::h_r(double r) const {
  const cd kr = k_ * r;
  return -k_ * std::exp(-kr) * (1.0 + 1.0 / kr + 1.0 / (kr * kr));
}
UnsteadyStokes::cd UnsteadyStokes::disturbance(double r) const { return a_ / r + b_ * h(r); }
UnsteadyStokes::cd UnsteadyStokes::disturbance_r(double r) const { return -a_ / (r * r) + b_ * h_r(r); }
void UnsteadyStokes::disturbance_and_derivative(double r, cd& d, cd& d_r) const {
  const cd kr = k_ * r, e = std::exp(-kr), q = 1.0 / kr;
  d = a_ / r + b_ * (1.0 + q) * e;
  d_r = -a_ / (r * r) - b_ * k_ * e * (1.0 + q + q * q);
}
UnsteadyStokes::cd UnsteadyStokes::f(double r) const { return 0.5 * u0_ * r * r + disturbance(r); }
UnsteadyStokes::cd UnsteadyStokes::f_r(double r) const { return u0_ * r - a_ / (r * r) + b_ * h_r(r); }
UnsteadyStokes::cd UnsteadyStokes::zeta(double r) const { return b_ * k_ * k_ * h(r); }
UnsteadyStokes::cd UnsteadyStokes::zeta_r(double r) const { return b_ * k_ * k_ * h_r(r); }
UnsteadyStokes::cd UnsteadyStokes::force_over_6pi_eta_r() const {
  return 2.0 / 9.0 * (2.0 * zeta(1.0) - zeta_r(1.0));
}
UnsteadyStokes::cd UnsteadyStokes::force_landau_lifshitz() const {
  const cd du_dt = cd(0.0, -1.0) * u0_;  // time factor exp(-i t)
  return u0_ * (1.0 + 1.0 / delta_) + (1.0 / delta_ + 2.0 / (3.0 * delta_ * delta_)) * du_dt;
}

}  // namespace sonodem::streaming
