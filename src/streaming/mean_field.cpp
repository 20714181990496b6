#include "streaming/mean_field.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "streaming/legendre.hpp"
#include "streaming/sphere_flow.hpp"

namespace sonodem::streaming {

MeanField::MeanField(Eigen::MatrixXd f, double xi_max) : f_(std::move(f)), xi_max_(xi_max) {
  h_ = xi_max_ / static_cast<double>(f_.rows() - 1);
  fxi_ = xi_derivative(f_, h_);
}

void MeanField::mode_values(double r, int n, double& f, double& f_xi) const {
  f = f_xi = 0.0;
  const double xi = std::log(std::max(r, 1.0));
  if (xi > xi_max_) return;
  const Eigen::Index J = f_.rows() - 1;
  const Eigen::Index j = std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::floor(xi / h_)), 0, J - 1);
  const double s = xi / h_ - static_cast<double>(j), s2 = s * s, s3 = s2 * s;
  const double f0 = f_(j, n - 1), f1 = f_(j + 1, n - 1), g0 = fxi_(j, n - 1), g1 = fxi_(j + 1, n - 1);
  f = (2 * s3 - 3 * s2 + 1) * f0 + (s3 - 2 * s2 + s) * h_ * g0 + (-2 * s3 + 3 * s2) * f1 + (s3 - s2) * h_ * g1;
  f_xi = (6 * s2 - 6 * s) / h_ * f0 + (3 * s2 - 4 * s + 1) * g0 + (-6 * s2 + 6 * s) / h_ * f1 + (3 * s2 - 2 * s) * g1;
}

PolarVelocity MeanField::at(double r, double mu) const {
  const double xi = std::log(std::max(r, 1.0));
  if (xi > xi_max_) return {};
  // Cubic Hermite in xi with the grid's central differences as slopes: C1, and u_theta is the
  // exact derivative of the same f that gives u_r, so the evaluated field is divergence-free.
  const Eigen::Index J = f_.rows() - 1;
  const Eigen::Index j = std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::floor(xi / h_)), 0, J - 1);
  const double s = xi / h_ - static_cast<double>(j), s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = (s3 - 2 * s2 + s) * h_, h01 = -2 * s3 + 3 * s2, h11 = (s3 - s2) * h_;
  const double d00 = (6 * s2 - 6 * s) / h_, d10 = 3 * s2 - 4 * s + 1, d01 = (-6 * s2 + 6 * s) / h_, d11 = 3 * s2 - 2 * s;
  std::vector<double> p, dp;
  const int N = modes();
  legendre_values(N, mu, p, dp);
  double sr = 0.0, st = 0.0;
  for (int n = 1; n <= N; ++n) {
    const double f0 = f_(j, n - 1), f1 = f_(j + 1, n - 1), g0 = fxi_(j, n - 1), g1 = fxi_(j + 1, n - 1);
    const double fn = h00 * f0 + h10 * g0 + h01 * f1 + h11 * g1;
    const double fx = d00 * f0 + d10 * g0 + d01 * f1 + d11 * g1;
    sr += fn * n * (n + 1.0) * p[n];
    st += fx * dp[n];
  }
  const double inv_r2 = 1.0 / (r * r);
  const double sin_t = std::sqrt(std::max(0.0, 1.0 - mu * mu));
  return {sr * inv_r2, -sin_t * st * inv_r2};
}

}  // namespace sonodem::streaming
