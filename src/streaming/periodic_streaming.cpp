#include "streaming/periodic_streaming.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "streaming/unsteady_stokes.hpp"

namespace sonodem::streaming {

double relative_difference_at_each_r(const MeanField& a, const MeanField& b, double r_min, double r_max) {
  double worst = 0.0;
  for (double xi = std::log(r_min); xi <= std::log(r_max) + 1e-12; xi += 0.05) {
    const double r = std::exp(xi);
    double diff = 0.0, scale = 0.0;
    for (int k = 0; k <= 36; ++k) {
      const double mu = std::cos(std::numbers::pi * k / 36.0);
      const PolarVelocity va = a.at(r, mu), vb = b.at(r, mu);
      diff = std::max({diff, std::abs(va.u_r - vb.u_r), std::abs(va.u_theta - vb.u_theta)});
      scale = std::max({scale, std::abs(vb.u_r), std::abs(vb.u_theta)});
    }
    if (scale > 0.0) worst = std::max(worst, diff / scale);
  }
  return worst;
}

StreamingResult solve_periodic_streaming(const StreamingParams& p) {
  SolverParams sp;
  sp.grid = p.grid;
  sp.nu = 1.0 / p.m2;
  sp.dt = 2.0 * std::numbers::pi / p.steps_per_period;
  const double eps = p.eps;
  SphereFlowSolver solver(sp, [eps](double t) { return eps * std::sin(t); });

  // Start on the unsteady Stokes state at t = 0: U = eps sin t = Re(i eps exp(-i t)).
  const UnsteadyStokes lin(p.m2, {0.0, eps});
  Eigen::MatrixXd f0 = Eigen::MatrixXd::Zero(p.grid.radial_intervals + 1, p.grid.modes);
  for (Eigen::Index j = 0; j < f0.rows(); ++j) f0(j, 0) = lin.disturbance(std::exp(solver.xi()(j))).real();
  solver.set_state(f0, 0.0);

  StreamingResult res;
  MeanField previous;
  for (int period = 1; period <= p.max_periods; ++period) {
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(f0.rows(), f0.cols());
    double fmax = 0.0;
    for (int s = 0; s < p.steps_per_period; ++s) {
      solver.step();
      sum += solver.psi();
      fmax = std::max(fmax, std::abs(solver.force_over_6pi_eta_r()));
    }
    // The uniform-stream part averages to zero; the disturbance average is the streaming.
    MeanField mean(sum / p.steps_per_period, p.grid.xi_max);
    res.periods = period;
    res.force_amplitude = fmax;
    if (period > 1) res.last_change = relative_difference_at_each_r(mean, previous, 1.05, p.r_check);
    res.mean = mean;
    if (period >= p.min_periods && res.last_change < p.tol) break;
    previous = std::move(mean);
  }
  return res;
}

}  // namespace sonodem::streaming
