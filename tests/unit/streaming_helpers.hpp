#pragma once
// Shared by the streaming unit tests and the full-resolution validation: the reference table of
// the Table 1 sphere at 1 kHz and the linear-regime comparison.
#include <cmath>
#include <complex>
#include <map>
#include <numbers>
#include <string>

#include "io/csv.hpp"
#include "physics/gas.hpp"
#include "streaming/periodic_streaming.hpp"
#include "streaming/unsteady_stokes.hpp"

namespace sonodem::test {

struct LinearCheck {
  double force_rel = 0.0;  // max |F - F_LL| over max |F_LL| in the third period
  double field_rel = 0.0;  // max |f - f_LL| / r^2 over max |f_LL| / r^2, r <= 50 R
};

// eps = 1e-4 (the nonlinear term is 1e-4 of the linear ones), started on the analytic state.
inline LinearCheck linear_regime_errors(double m2, int modes, int intervals, int steps_per_period) {
  using namespace sonodem::streaming;
  const double eps = 1e-4;
  SolverParams sp;
  sp.grid.modes = modes;
  sp.grid.radial_intervals = intervals;
  sp.grid.xi_max = std::log(1000.0);
  sp.nu = 1.0 / m2;
  sp.dt = 2.0 * std::numbers::pi / steps_per_period;
  SphereFlowSolver s(sp, [eps](double t) { return eps * std::sin(t); });
  const UnsteadyStokes lin(m2, {0.0, eps});
  Eigen::MatrixXd f0 = Eigen::MatrixXd::Zero(intervals + 1, modes);
  for (int j = 0; j <= intervals; ++j) f0(j, 0) = lin.disturbance(std::exp(s.xi()(j))).real();
  s.set_state(f0, 0.0);
  double ferr = 0.0, fmax = 0.0, perr = 0.0, pmax = 0.0;
  for (int k = 0; k < 3 * steps_per_period; ++k) {
    s.step();
    if (k < 2 * steps_per_period) continue;
    const std::complex<double> phase = std::exp(std::complex<double>(0.0, -s.time()));
    const double fa = (lin.force_over_6pi_eta_r() * phase).real();
    fmax = std::max(fmax, std::abs(fa));
    ferr = std::max(ferr, std::abs(s.force_over_6pi_eta_r() - fa));
    for (int j = 0; j <= intervals; ++j) {
      const double r = std::exp(s.xi()(j));
      if (r > 50.0) break;
      const double an = (lin.disturbance(r) * phase).real();
      pmax = std::max(pmax, std::abs(an) / (r * r));
      perr = std::max(perr, std::abs(an - s.psi()(j, 0)) / (r * r));
    }
  }
  return {ferr / fmax, perr / pmax};
}

// data/streaming_reference.csv: u_s [mm/s] of the Table 1 sphere (R = 4 um, glass, U0 = 0.44 m/s)
// at 1 kHz, from an independent solver; W_m_s is the slip amplitude |U0 (mu - 1)|.
class StreamingReference {
 public:
  explicit StreamingReference(const std::string& file) : table_(read_csv(file)) {
    const Gas air;
    const auto& row = table_.rows.front();
    omega_ = 2.0 * std::numbers::pi * std::stod(row[col("f_hz")]);
    w_ = std::stod(row[col("W_m_s")]);
    nu_ = air.kinematic_viscosity();
  }
  static constexpr double kRadius = 4e-6;  // [m]
  streaming::StreamingParams params() const {
    streaming::StreamingParams p;
    p.eps = w_ / (omega_ * kRadius);
    p.m2 = omega_ * kRadius * kRadius / nu_;
    return p;
  }
  // For each r of the table: max over theta and both components of |u - u_ref| over max |u_r,ref|.
  std::map<double, double> errors_at_each_r(const streaming::MeanField& m) const {
    return errors_at_each_r([&m](double r, double mu) { return m.at(r, mu); });
  }
  // field(r [R], mu) -> u_s [omega R].
  template <class Field>
  std::map<double, double> errors_at_each_r(const Field& field) const {
    std::map<double, std::pair<double, double>> acc;
    const double unit_mm_s = omega_ * kRadius * 1e3;
    for (const auto& row : table_.rows) {
      const double r_um = std::stod(row[col("r_um")]);
      const double th = std::stod(row[col("theta_deg")]) * std::numbers::pi / 180.0;
      const streaming::PolarVelocity u = field(r_um * 1e-6 / kRadius, std::cos(th));
      auto& a = acc[r_um];
      a.first = std::max({a.first, std::abs(u.u_r * unit_mm_s - std::stod(row[col("u_r_mm_s")])),
                          std::abs(u.u_theta * unit_mm_s - std::stod(row[col("u_theta_mm_s")]))});
      a.second = std::max(a.second, std::abs(std::stod(row[col("u_r_mm_s")])));
    }
    std::map<double, double> out;
    for (const auto& [r, a] : acc) out[r] = a.first / a.second;
    return out;
  }

 private:
  int col(const char* name) const { return table_.column(name); }
  CsvTable table_;
  double omega_ = 0.0, w_ = 0.0, nu_ = 0.0;
};

}  // namespace sonodem::test

namespace sonodem::test {

// Steady drag at Re = 2 U R / nu over Stokes's 6 pi eta R U: the time-dependent solver with a
// constant stream (U = 1, R = 1, nu = 2/Re) from the Stokes state to t_end [R/U].
inline double steady_drag_ratio(double re, int modes, int intervals, double r_max, double dt, double t_end) {
  using namespace sonodem::streaming;
  SolverParams sp;
  sp.grid = {modes, intervals, std::log(r_max)};
  sp.nu = 2.0 / re;
  sp.dt = dt;
  SphereFlowSolver s(sp, [](double) { return 1.0; });
  Eigen::MatrixXd f0 = Eigen::MatrixXd::Zero(intervals + 1, modes);
  for (int j = 0; j <= intervals; ++j) {
    const double r = std::exp(s.xi()(j));
    f0(j, 0) = -0.75 * r + 0.25 / r;  // Stokes: f = (r^2 - 3r/2 + 1/(2r)) / 2, less the stream
  }
  s.set_state(f0, 0.0);
  while (s.time() < t_end) s.step();
  return s.force_over_6pi_eta_r();
}

// Chester and Breach (1969): C_D = 24/Re [1 + 3/16 Re + 9/160 Re^2 (ln(Re/2) + gamma + 5/3 ln 2
// - 323/360) + 27/640 Re^3 ln(Re/2) + O(Re^3)], as a ratio to Stokes's drag.
inline double chester_breach_ratio(double re) {
  const double l = std::log(re / 2.0);
  return 1.0 + 3.0 / 16.0 * re + 9.0 / 160.0 * re * re * (l + 0.5772156649 + 5.0 / 3.0 * std::log(2.0) - 323.0 / 360.0) +
         27.0 / 640.0 * re * re * re * l;
}

}  // namespace sonodem::test
