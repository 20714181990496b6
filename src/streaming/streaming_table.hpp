#pragma once
// Table of the mean (streaming) field u_s over the dimensionless groups of docs/model.md 5.2,
// eps = W/(omega R) and M2 = omega R^2/nu, built by `sonodem streaming-table` from
// solve_periodic_streaming and shipped as data/streaming_table.csv.
//
// Stored per node (eps, M2): the even stream-function modes of the period average (odd ones
// vanish by fore-aft symmetry) normalised by delta^2 W Re, on a grid of eta = ln(r/delta),
// delta = sqrt(2 nu/omega) = R sqrt(2/M2), Re = 2 W R/nu = 2 eps M2:
//   G_n(eta) = f_n / ((delta/R)^2 2 eps^2 M2)   (f_n in R^2 omega R, sphere_flow.hpp)
// so that, with rho = r/delta,
//   u_r / (W Re) = sum_n G_n n (n+1) P_n(mu) / rho^2,  u_theta / (W Re) = -sin sum_n G_n' P_n' / rho^2.
// Normalised this way the modes depend weakly on (eps, M2) (u_s scales as W Re, the eddy sits
// at r ~ 2.27 delta). Between nodes: bilinear in (ln eps, ln M2) at fixed eta; in eta, cubic
// Hermite. Inside the sphere of a node (eta < ln(R/delta)) G = 0; beyond eta_max u_s = 0.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "streaming/mean_field.hpp"

namespace sonodem::streaming {

struct TableSpec {
  std::vector<double> eps;  // ascending
  std::vector<double> m2;   // ascending
  double max_re = 6.0;      // nodes with 2 eps M2 above this are not computed
  int modes = 8;            // solver modes (the table keeps the even ones)
  double eta_max = 3.0;     // ln(r_max/delta)
  double eta_step = 0.05;
  double xi_step = 0.05;    // solver grid in ln(r/R)
  double tol = 2e-3;        // periodic-state tolerance at each r <= 10 delta
  int max_periods = 40;
};

// The range of issue 9 (Table 1 spheres 0.5-10 kHz; fly ash 0.3-5 um, 0.5-5 kHz, 130-155 dB).
TableSpec default_table_spec();

class StreamingTable {
 public:
  using Progress = std::function<void(double eps, double m2, int periods, double change, double seconds)>;
  static StreamingTable build(const TableSpec& spec, const Progress& progress = {});
  static StreamingTable load(const std::filesystem::path& file);  // throws std::runtime_error
  void save(const std::filesystem::path& file) const;

  // Whether (eps, M2) lies in a cell whose four nodes were computed.
  bool covers(double eps, double m2) const;
  // The normalised modes G_n(eta) at (eps, M2) (bilinear between nodes); rows eta_k, columns
  // the even modes n = 2, 4, ...; throws std::out_of_range outside the table.
  Eigen::MatrixXd modes_at(double eps, double m2) const;
  const std::vector<double>& eps() const { return eps_; }
  const std::vector<double>& m2() const { return m2_; }
  double eta_min() const { return eta_min_; }
  double eta_step() const { return eta_step_; }
  int eta_points() const { return eta_points_; }
  int even_modes() const { return even_modes_; }

 private:
  std::vector<double> eps_, m2_;
  double eta_min_ = 0.0, eta_step_ = 0.05;
  int eta_points_ = 0, even_modes_ = 0;
  std::vector<Eigen::MatrixXd> nodes_;  // index i_eps * m2.size() + i_m2; empty if not computed
};

// u_s / (W Re) from normalised modes (rows eta_min + k eta_step), at rho = r/delta and mu.
class NormalisedStreaming {
 public:
  NormalisedStreaming() = default;
  NormalisedStreaming(Eigen::MatrixXd g, double eta_min, double eta_step);
  PolarVelocity at(double rho, double mu) const;
  // u_r and v = u_theta / sin(theta) (the form the Cartesian wake needs; no division by sin).
  PolarVelocity axial(double rho, double mu) const;
  double rho_max() const { return rho_max_; }
  const Eigen::MatrixXd& modes() const { return g_; }
  const Eigen::MatrixXd& mode_derivatives() const { return gp_; }  // dG_n/deta

 private:
  Eigen::MatrixXd g_, gp_;
  double eta_min_ = 0.0, h_ = 1.0, rho_max_ = 0.0;
};

}  // namespace sonodem::streaming
