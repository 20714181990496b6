#include "streaming/streaming_table.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "streaming/legendre.hpp"
#include "streaming/periodic_streaming.hpp"

namespace sonodem::streaming {

TableSpec default_table_spec() {
  TableSpec s;
  s.eps = {1.5, 3.0, 6.0, 12.0, 25.0, 50.0, 100.0, 250.0};
  // M2 at three nodes per decade: linear interpolation in ln M2 at fixed r/delta errs by 19 % at
  // one node per decade near the sphere, where the field scales with R rather than delta.
  for (int k = 0; k <= 12; ++k) s.m2.push_back(std::pow(10.0, -5.0 + k / 3.0));
  return s;
}

namespace {
// Explicit advection: the steps per period grow with the excursion (400 is unstable at eps 250).
int steps_per_period(double eps) { return eps <= 30.0 ? 200 : static_cast<int>(std::ceil(eps * 3.2 / 50.0) * 50.0); }

Eigen::MatrixXd node_modes(const TableSpec& spec, double eps, double m2, int eta_points, double eta_min, int& periods,
                           double& change) {
  const double delta = std::sqrt(2.0 / m2);  // [R]
  StreamingParams p;
  p.eps = eps;
  p.m2 = m2;
  p.grid.modes = spec.modes;
  p.grid.xi_max = std::log(std::max(1000.0, 100.0 * delta));
  p.grid.radial_intervals = static_cast<int>(std::ceil(p.grid.xi_max / spec.xi_step));
  p.steps_per_period = steps_per_period(eps);
  p.max_periods = spec.max_periods;
  p.tol = spec.tol;
  p.r_check = 10.0 * delta;
  StreamingResult res = solve_periodic_streaming(p);
  if (!std::isfinite(res.mean.at(delta, 1.0).u_r)) {  // unstable: halve the step once
    p.steps_per_period *= 2;
    res = solve_periodic_streaming(p);
  }
  periods = res.periods;
  change = res.last_change;
  const int ne = spec.modes / 2;
  const double norm = delta * delta * 2.0 * eps * eps * m2;
  Eigen::MatrixXd g = Eigen::MatrixXd::Zero(eta_points, ne);
  for (int k = 0; k < eta_points; ++k) {
    const double r = std::exp(eta_min + k * spec.eta_step) * delta;
    if (r < 1.0) continue;
    for (int e = 0; e < ne; ++e) {
      double f, fx;
      res.mean.mode_values(r, 2 * e + 2, f, fx);
      g(k, e) = f / norm;
    }
  }
  return g;
}
}  // namespace

StreamingTable StreamingTable::build(const TableSpec& spec, const Progress& progress) {
  StreamingTable t;
  t.eps_ = spec.eps;
  t.m2_ = spec.m2;
  t.eta_step_ = spec.eta_step;
  t.even_modes_ = spec.modes / 2;
  t.eta_min_ = std::floor(std::log(std::sqrt(spec.m2.front() / 2.0)) / spec.eta_step) * spec.eta_step;
  t.eta_points_ = static_cast<int>(std::round((spec.eta_max - t.eta_min_) / spec.eta_step)) + 1;
  const int ne = static_cast<int>(spec.eps.size()), nm = static_cast<int>(spec.m2.size());
  t.nodes_.assign(ne * nm, Eigen::MatrixXd());
#pragma omp parallel for schedule(dynamic)
  for (int idx = 0; idx < ne * nm; ++idx) {
    const double eps = spec.eps[idx / nm], m2 = spec.m2[idx % nm];
    if (2.0 * eps * m2 > spec.max_re) continue;
    const auto t0 = std::chrono::steady_clock::now();
    int periods = 0;
    double change = 0.0;
    Eigen::MatrixXd g = node_modes(spec, eps, m2, t.eta_points_, t.eta_min_, periods, change);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
#pragma omp critical
    {
      t.nodes_[idx] = std::move(g);
      if (progress) progress(eps, m2, periods, change, sec);
    }
  }
  return t;
}

void StreamingTable::save(const std::filesystem::path& file) const {
  std::ofstream out(file);
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", file.string()));
  out << "# sonodem streaming table (docs/streaming.md): G_n(eta) = f_n / ((delta/R)^2 2 eps^2 M2), eta = ln(r/delta)\n";
  out << fmt::format("grid,{},{},{},{}\n", eta_min_, eta_step_, eta_points_, even_modes_);
  out << "eps";
  for (double e : eps_) out << fmt::format(",{}", e);
  out << "\nm2";
  for (double m : m2_) out << fmt::format(",{}", m);
  out << "\n";
  for (std::size_t i = 0; i < eps_.size(); ++i)
    for (std::size_t j = 0; j < m2_.size(); ++j) {
      const Eigen::MatrixXd& g = nodes_[i * m2_.size() + j];
      if (g.size() == 0) continue;
      for (int e = 0; e < even_modes_; ++e) {
        out << fmt::format("{},{},{}", eps_[i], m2_[j], 2 * e + 2);
        for (int k = 0; k < eta_points_; ++k) out << fmt::format(",{:.5g}", g(k, e));
        out << "\n";
      }
    }
}

namespace {
std::vector<double> numbers_after_label(const std::string& line, const char* label) {
  std::stringstream ss(line);
  std::string cell;
  std::getline(ss, cell, ',');
  if (cell != label) throw std::runtime_error(fmt::format("streaming table: expected '{}' line, got '{}'", label, cell));
  std::vector<double> v;
  while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
  return v;
}
}  // namespace

StreamingTable StreamingTable::load(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(fmt::format("cannot open streaming table {}", file.string()));
  StreamingTable t;
  std::string line;
  std::getline(in, line);  // comment
  std::getline(in, line);
  const std::vector<double> grid = numbers_after_label(line, "grid");
  if (grid.size() != 4) throw std::runtime_error("streaming table: bad grid line");
  t.eta_min_ = grid[0];
  t.eta_step_ = grid[1];
  t.eta_points_ = static_cast<int>(grid[2]);
  t.even_modes_ = static_cast<int>(grid[3]);
  std::getline(in, line);
  t.eps_ = numbers_after_label(line, "eps");
  std::getline(in, line);
  t.m2_ = numbers_after_label(line, "m2");
  t.nodes_.assign(t.eps_.size() * t.m2_.size(), Eigen::MatrixXd());
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    std::vector<double> v;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    if (static_cast<int>(v.size()) != 3 + t.eta_points_) throw std::runtime_error("streaming table: bad row");
    const auto i = std::find(t.eps_.begin(), t.eps_.end(), v[0]) - t.eps_.begin();
    const auto j = std::find(t.m2_.begin(), t.m2_.end(), v[1]) - t.m2_.begin();
    const int e = (static_cast<int>(v[2]) - 2) / 2;
    if (i == static_cast<long>(t.eps_.size()) || j == static_cast<long>(t.m2_.size()) || e < 0 || e >= t.even_modes_)
      throw std::runtime_error("streaming table: row outside the axes");
    Eigen::MatrixXd& g = t.nodes_[i * t.m2_.size() + j];
    if (g.size() == 0) g = Eigen::MatrixXd::Zero(t.eta_points_, t.even_modes_);
    for (int k = 0; k < t.eta_points_; ++k) g(k, e) = v[3 + k];
  }
  return t;
}

namespace {
// Index i with axis[i] <= x <= axis[i+1] and the weight of i + 1 in ln x; -1 when outside.
int cell(const std::vector<double>& axis, double x, double& w) {
  for (std::size_t i = 0; i + 1 < axis.size(); ++i)
    if (x >= axis[i] && x <= axis[i + 1]) {
      w = std::log(x / axis[i]) / std::log(axis[i + 1] / axis[i]);
      return static_cast<int>(i);
    }
  return -1;
}
}  // namespace

bool StreamingTable::covers(double eps, double m2) const {
  double we, wm;
  const int i = cell(eps_, eps, we), j = cell(m2_, m2, wm);
  if (i < 0 || j < 0) return false;
  const std::size_t nm = m2_.size();
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      if (nodes_[(i + a) * nm + j + b].size() == 0) return false;
  return true;
}

Eigen::MatrixXd StreamingTable::modes_at(double eps, double m2) const {
  if (!covers(eps, m2))
    throw std::out_of_range(fmt::format("streaming table: eps = {:.4g}, M2 = {:.4g} is outside the table (eps {}..{}, M2 {}..{}, "
                                        "Re = 2 eps M2 within the computed nodes)",
                                        eps, m2, eps_.front(), eps_.back(), m2_.front(), m2_.back()));
  double we = 0.0, wm = 0.0;  // set by cell(); initialised for GCC's sanitizer build, which cannot see it
  const int i = cell(eps_, eps, we), j = cell(m2_, m2, wm);
  const std::size_t nm = m2_.size();
  return (1 - we) * (1 - wm) * nodes_[i * nm + j] + (1 - we) * wm * nodes_[i * nm + j + 1] +
         we * (1 - wm) * nodes_[(i + 1) * nm + j] + we * wm * nodes_[(i + 1) * nm + j + 1];
}

NormalisedStreaming::NormalisedStreaming(Eigen::MatrixXd g, double eta_min, double eta_step)
    : g_(std::move(g)), eta_min_(eta_min), h_(eta_step) {
  gp_ = xi_derivative(g_, h_);
  rho_max_ = std::exp(eta_min_ + h_ * static_cast<double>(g_.rows() - 1));
}

PolarVelocity NormalisedStreaming::at(double rho, double mu) const {
  const PolarVelocity a = axial(rho, mu);
  return {a.u_r, std::sqrt(std::max(0.0, 1.0 - mu * mu)) * a.u_theta};
}

PolarVelocity NormalisedStreaming::axial(double rho, double mu) const {
  if (!(rho > 0.0) || rho >= rho_max_) return {};
  const double x = (std::log(rho) - eta_min_) / h_;
  if (x < 0.0) return {};
  const Eigen::Index k = std::min<Eigen::Index>(static_cast<Eigen::Index>(x), g_.rows() - 2);
  const double s = x - static_cast<double>(k), s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = (s3 - 2 * s2 + s) * h_, h01 = -2 * s3 + 3 * s2, h11 = (s3 - s2) * h_;
  const double d00 = (6 * s2 - 6 * s) / h_, d10 = 3 * s2 - 4 * s + 1, d01 = (-6 * s2 + 6 * s) / h_, d11 = 3 * s2 - 2 * s;
  const int ne = static_cast<int>(g_.cols()), nmax = 2 * ne;
  double p[64], dp[64];  // Legendre recursion up to nmax (<= 62)
  p[0] = 1.0; dp[0] = 0.0; p[1] = mu; dp[1] = 1.0;
  for (int n = 2; n <= nmax; ++n) {
    p[n] = ((2.0 * n - 1.0) * mu * p[n - 1] - (n - 1.0) * p[n - 2]) / n;
    dp[n] = n * p[n - 1] + mu * dp[n - 1];
  }
  double sr = 0.0, st = 0.0;
  for (int e = 0; e < ne; ++e) {
    const int n = 2 * e + 2;
    const double g0 = g_(k, e), g1 = g_(k + 1, e), q0 = gp_(k, e), q1 = gp_(k + 1, e);
    sr += (h00 * g0 + h10 * q0 + h01 * g1 + h11 * q1) * n * (n + 1.0) * p[n];
    st += (d00 * g0 + d10 * q0 + d01 * g1 + d11 * q1) * dp[n];
  }
  const double inv = 1.0 / (rho * rho);
  return {sr * inv, -st * inv};
}

}  // namespace sonodem::streaming
