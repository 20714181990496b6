#pragma once
// Axisymmetric unsteady Navier-Stokes flow past a fixed sphere in a uniform far stream U(t) e_x
// (docs/model.md 5.2). Dimensionless: lengths in units of the radius R, time in a unit T0 of the
// caller's choice, velocities in R/T0, kinematic viscosity nu in R^2/T0 (the oscillating problem
// uses T0 = 1/omega, so U = eps sin t and nu = 1/M2).
//
// Stokes stream function psi(r, theta), u_r = psi_theta / (r^2 sin), u_theta = -psi_r / (r sin);
// zeta = E^2 psi = -r sin(theta) omega_phi, with E^2 = d_rr + (sin/r^2) d_theta (d_theta / sin).
// With varpi = r sin(theta), the vorticity equation reads
//   d zeta/dt = nu E^2 zeta - varpi^2 u . grad(zeta / varpi^2)
//             = nu E^2 zeta - [u_r zeta_r + u_theta zeta_theta / r
//                               - 2 zeta (u_r sin + u_theta cos) / (r sin)].
// Expansion psi = U r^2 Q_1 / 2 + sum_n f_n(xi, t) Q_n(mu), zeta = sum_n z_n Q_n (legendre.hpp),
// xi = ln r: E^2 (f Q_n) = e^{-2 xi} (f_xixi - f_xi - n (n + 1) f) Q_n. The unknowns f_n are the
// disturbance of the uniform stream.
//
// Numerics: second-order central differences on a uniform xi grid (0 .. xi_max); per mode, psi
// and zeta are solved together (no vorticity boundary condition needed): f = 0 - U/2 delta_n1 and
// f_xi = -U delta_n1 at r = 1 (no slip, one-sided second order), f = z = 0 at r = e^{xi_max}.
// Time: IMEX BDF2 (viscous implicit, sparse LU per mode factorised once; nonlinear term by
// second-order extrapolation, evaluated pseudo-spectrally at K Gauss-Legendre points, K >= (3N+1)/2
// so that the projection is exact). The first step is backward Euler.
#include <Eigen/Dense>
#include <Eigen/SparseLU>
#include <functional>
#include <memory>
#include <vector>

namespace sonodem::streaming {

struct GridParams {
  int modes = 16;             // N, angular modes n = 1 .. N
  int radial_intervals = 300; // J, intervals in xi = ln(r/R)
  double xi_max = 6.907755;   // ln(1000): outer boundary at 1000 R
};

struct SolverParams {
  GridParams grid;
  double nu = 1.0;  // kinematic viscosity [R^2 / T0]
  double dt = 0.01; // time step [T0]
  bool stokes = false;  // drop the nonlinear term (the unsteady Stokes equations)
};

using FarStream = std::function<double(double)>;  // U(t) [R / T0]

class SphereFlowSolver {
 public:
  SphereFlowSolver(const SolverParams& p, FarStream far_stream);
  ~SphereFlowSolver();

  // Sets the disturbance modes (rows: xi_j, columns: n - 1) at time t; zeta follows from psi.
  void set_state(const Eigen::MatrixXd& f, double t);
  void step();

  double time() const { return t_; }
  const Eigen::VectorXd& xi() const { return xi_; }
  const Eigen::MatrixXd& psi() const { return f_; }    // disturbance f_n(xi_j)
  const Eigen::MatrixXd& zeta() const { return z_; }   // z_n(xi_j)
  const SolverParams& params() const { return p_; }
  // Force on the sphere along e_x over 6 pi eta R (velocity unit R/T0): F = (4/3) pi eta R
  // (2 z_1 - z_1,xi) at r = 1 (pressure from the wall momentum balance plus friction).
  double force_over_6pi_eta_r() const;

 private:
  struct ModeSystem;
  void nonlinear(Eigen::MatrixXd& out) const;
  void solve(double gamma, const Eigen::MatrixXd& rhs_zeta, double u_new);

  SolverParams p_;
  FarStream far_;
  double t_ = 0.0;
  int nsteps_ = 0;
  Eigen::VectorXd xi_, inv_r_, inv_r2_;
  Eigen::MatrixXd f_, z_, z_prev_, n_prev_;
  Eigen::MatrixXd pn_, dpn_, proj_;  // N x K basis at the Gauss points, K x N projection
  Eigen::VectorXd mu_;
  std::vector<std::unique_ptr<ModeSystem>> be_, bdf2_;
};

// Central first derivative in xi (one-sided second order at the ends), column by column.
Eigen::MatrixXd xi_derivative(const Eigen::MatrixXd& f, double h);

}  // namespace sonodem::streaming
