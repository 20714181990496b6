#include "streaming/sphere_flow.hpp"

#include <Eigen/SparseCore>
#include <cmath>
#include <stdexcept>

#include "streaming/legendre.hpp"

namespace sonodem::streaming {

namespace {
double mode_eigen(int n) { return n * (n + 1.0); }
}  // namespace

// One mode's coupled (psi, zeta) system, unknowns interleaved (psi_j at 2j, zeta_j at 2j + 1) so
// that the matrix is banded; factorised once for a given gamma = (BDF coefficient) / dt.
struct SphereFlowSolver::ModeSystem {
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  ModeSystem(int n, double gamma, double nu, const Eigen::VectorXd& xi, double h) {
    const int J = static_cast<int>(xi.size()) - 1;
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(10 * (J + 1));
    t.emplace_back(0, 0, 1.0);                 // f(1) = -U/2 delta_n1
    t.emplace_back(1, 0, -3.0);                // f_xi(1) = -U delta_n1 (times 2h)
    t.emplace_back(1, 2, 4.0);
    t.emplace_back(1, 4, -1.0);
    for (int j = 1; j < J; ++j) {
      const double e = std::exp(-2.0 * xi(j));
      const double a = e * (1.0 / (h * h) + 0.5 / h), c = e * (1.0 / (h * h) - 0.5 / h);
      const double b = e * (-2.0 / (h * h) - mode_eigen(n));
      const int rp = 2 * j, rz = 2 * j + 1;
      t.emplace_back(rp, rz, 1.0);  // z - E_n^2 f = 0
      t.emplace_back(rp, 2 * (j - 1), -a);
      t.emplace_back(rp, 2 * j, -b);
      t.emplace_back(rp, 2 * (j + 1), -c);
      t.emplace_back(rz, rz, gamma - nu * b);  // gamma z - nu E_n^2 z = rhs
      t.emplace_back(rz, 2 * (j - 1) + 1, -nu * a);
      t.emplace_back(rz, 2 * (j + 1) + 1, -nu * c);
    }
    t.emplace_back(2 * J, 2 * J, 1.0);
    t.emplace_back(2 * J + 1, 2 * J + 1, 1.0);
    Eigen::SparseMatrix<double> m(2 * (J + 1), 2 * (J + 1));
    m.setFromTriplets(t.begin(), t.end());
    lu.compute(m);
    if (lu.info() != Eigen::Success) throw std::runtime_error("streaming: mode matrix is singular");
  }
};

SphereFlowSolver::~SphereFlowSolver() = default;

SphereFlowSolver::SphereFlowSolver(const SolverParams& p, FarStream far_stream) : p_(p), far_(std::move(far_stream)) {
  const int J = p.grid.radial_intervals, N = p.grid.modes;
  if (J < 8 || N < 1 || !(p.grid.xi_max > 0.0) || !(p.nu > 0.0) || !(p.dt > 0.0))
    throw std::invalid_argument("streaming: invalid grid or time step");
  const double h = p.grid.xi_max / J;
  xi_ = Eigen::VectorXd::LinSpaced(J + 1, 0.0, p.grid.xi_max);
  inv_r_ = (-xi_.array()).exp();
  inv_r2_ = inv_r_.array().square();
  f_ = Eigen::MatrixXd::Zero(J + 1, N);
  z_ = f_;
  z_prev_ = f_;
  n_prev_ = f_;

  const int K = (3 * N + 1) / 2 + 1;
  const GaussLegendre g = gauss_legendre(K);
  mu_.resize(K);
  pn_.resize(N, K);
  dpn_.resize(N, K);
  proj_.resize(K, N);
  std::vector<double> pv, dv;
  for (int k = 0; k < K; ++k) {
    mu_(k) = g.nodes[k];
    legendre_values(N, g.nodes[k], pv, dv);
    for (int n = 1; n <= N; ++n) {
      pn_(n - 1, k) = mode_eigen(n) * pv[n];
      dpn_(n - 1, k) = dv[n];
      proj_(k, n - 1) = g.weights[k] * (1.0 - g.nodes[k] * g.nodes[k]) * dv[n] * (2.0 * n + 1.0) / (2.0 * mode_eigen(n));
    }
  }
  for (int n = 1; n <= N; ++n) {
    be_.push_back(std::make_unique<ModeSystem>(n, 1.0 / p.dt, p.nu, xi_, h));
    bdf2_.push_back(std::make_unique<ModeSystem>(n, 1.5 / p.dt, p.nu, xi_, h));
  }
}

Eigen::MatrixXd xi_derivative(const Eigen::MatrixXd& f, double h) {
  const Eigen::Index J = f.rows() - 1;
  Eigen::MatrixXd d(f.rows(), f.cols());
  d.row(0) = (-3.0 * f.row(0) + 4.0 * f.row(1) - f.row(2)) / (2.0 * h);
  d.middleRows(1, J - 1) = (f.middleRows(2, J - 1) - f.middleRows(0, J - 1)) / (2.0 * h);
  d.row(J) = (3.0 * f.row(J) - 4.0 * f.row(J - 1) + f.row(J - 2)) / (2.0 * h);
  return d;
}

void SphereFlowSolver::set_state(const Eigen::MatrixXd& f, double t) {
  const int J = p_.grid.radial_intervals, N = p_.grid.modes;
  const double h = p_.grid.xi_max / J;
  f_ = f;
  t_ = t;
  nsteps_ = 0;
  const Eigen::MatrixXd fx = xi_derivative(f_, h);
  for (int n = 1; n <= N; ++n) {
    const auto c = f_.col(n - 1);
    const double fxx0 = (2.0 * c(0) - 5.0 * c(1) + 4.0 * c(2) - c(3)) / (h * h);
    z_(0, n - 1) = fxx0 - fx(0, n - 1) - mode_eigen(n) * c(0);
    for (int j = 1; j < J; ++j)
      z_(j, n - 1) = inv_r2_(j) * ((c(j + 1) - 2.0 * c(j) + c(j - 1)) / (h * h) - fx(j, n - 1) - mode_eigen(n) * c(j));
    z_(J, n - 1) = 0.0;
  }
}

void SphereFlowSolver::nonlinear(Eigen::MatrixXd& out) const {
  if (p_.stokes) { out.setZero(f_.rows(), f_.cols()); return; }
  const double h = p_.grid.xi_max / p_.grid.radial_intervals;
  const double u = far_(t_);
  const Eigen::MatrixXd fx = xi_derivative(f_, h), zx = xi_derivative(z_, h);
  // u_r and V = u_theta / sin(theta) at (xi_j, mu_k), uniform stream included.
  Eigen::ArrayXXd ur = (inv_r2_.asDiagonal() * (f_ * pn_)).array().rowwise() + (u * mu_.transpose().array());
  Eigen::ArrayXXd v = -(inv_r2_.asDiagonal() * (fx * dpn_)).array() - u;
  const Eigen::ArrayXXd a = (zx * dpn_).array(), b = (z_ * pn_).array(), c = (z_ * dpn_).array();
  const Eigen::ArrayXXd vmu = v.rowwise() * mu_.transpose().array();
  // G = N / sin^2 = (u_r A + V B - 2 C (u_r + V mu)) / r.
  const Eigen::MatrixXd g = inv_r_.asDiagonal() * (ur * a + v * b - 2.0 * c * (ur + vmu)).matrix();
  out = g * proj_;
}

void SphereFlowSolver::solve(double gamma, const Eigen::MatrixXd& rhs_zeta, double u_new) {
  const int J = p_.grid.radial_intervals, N = p_.grid.modes;
  const double h = p_.grid.xi_max / J;
  auto& sys = gamma * p_.dt > 1.25 ? bdf2_ : be_;
  Eigen::VectorXd b(2 * (J + 1)), x;
  for (int n = 1; n <= N; ++n) {
    b.setZero();
    if (n == 1) { b(0) = -0.5 * u_new; b(1) = -2.0 * h * u_new; }
    for (int j = 1; j < J; ++j) b(2 * j + 1) = rhs_zeta(j, n - 1);
    x = sys[n - 1]->lu.solve(b);
    for (int j = 0; j <= J; ++j) { f_(j, n - 1) = x(2 * j); z_(j, n - 1) = x(2 * j + 1); }
  }
}

void SphereFlowSolver::step() {
  const double dt = p_.dt;
  Eigen::MatrixXd nk;
  nonlinear(nk);
  Eigen::MatrixXd rhs;
  double gamma;
  if (nsteps_ == 0) {
    gamma = 1.0 / dt;
    rhs = z_ / dt - nk;
  } else {
    gamma = 1.5 / dt;
    rhs = (4.0 * z_ - z_prev_) / (2.0 * dt) - (2.0 * nk - n_prev_);
  }
  z_prev_ = z_;
  n_prev_ = nk;
  t_ += dt;
  solve(gamma, rhs, far_(t_));
  ++nsteps_;
}

double SphereFlowSolver::force_over_6pi_eta_r() const {
  const double h = p_.grid.xi_max / p_.grid.radial_intervals;
  const double z0 = z_(0, 0), zx0 = (-3.0 * z_(0, 0) + 4.0 * z_(1, 0) - z_(2, 0)) / (2.0 * h);
  return 2.0 / 9.0 * (2.0 * z0 - zx0);
}

}  // namespace sonodem::streaming
