#pragma once
// The mean (streaming) field u_s of docs/model.md 5.2 from period-averaged stream-function modes:
//   u_r     =  sum_n f_n(r) n (n + 1) P_n(mu) / r^2
//   u_theta = -sin(theta) sum_n f_n,xi(r) P_n'(mu) / r^2      (xi = ln r, lengths in R)
// with f_n interpolated in xi (cubic Hermite on the solver's uniform xi grid, slopes by central
// differences), so that u_s is exactly divergence-free where it is evaluated.
// Velocities are in the caller's unit (omega R for the oscillating problem). u_r > 0 points away
// from the sphere, u_theta > 0 toward larger theta (theta from the axis e_x).
#include <Eigen/Dense>

namespace sonodem::streaming {

struct PolarVelocity {
  double u_r = 0.0;
  double u_theta = 0.0;
};

class MeanField {
 public:
  MeanField() = default;
  // f: rows xi_j = j xi_max / J (j = 0 .. J), columns modes n = 1 .. N.
  MeanField(Eigen::MatrixXd f, double xi_max);

  // Velocity at r (in radii, 1 <= r <= exp(xi_max)) and mu = cos(theta).
  PolarVelocity at(double r, double mu) const;
  // f_n and df_n/dxi at r (Hermite interpolant), n = 1 .. modes().
  void mode_values(double r, int n, double& f, double& f_xi) const;
  int modes() const { return static_cast<int>(f_.cols()); }
  double xi_max() const { return xi_max_; }
  const Eigen::MatrixXd& modes_matrix() const { return f_; }

 private:
  Eigen::MatrixXd f_, fxi_;
  double xi_max_ = 0.0, h_ = 0.0;
};

}  // namespace sonodem::streaming
