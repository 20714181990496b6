// docs/model.md 5.2: the streaming solver on coarse grids (seconds). The full-resolution
// validation (Chester and Breach drag, the reference at full resolution) is the
// `make validate-streaming` target (tests/validation/test_streaming_full.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "io/csv.hpp"
#include "streaming/legendre.hpp"
#include "streaming/periodic_streaming.hpp"
#include "streaming/unsteady_stokes.hpp"
#include "streaming_helpers.hpp"

using namespace sonodem::streaming;
using sonodem::test::StreamingReference;
using sonodem::test::LinearCheck;
using sonodem::test::linear_regime_errors;

TEST(StreamingLegendre, GaussRuleIsExactAndModesAreOrthogonal) {
  const GaussLegendre g = gauss_legendre(10);
  double s = 0.0;
  for (int k = 0; k < 10; ++k) s += g.weights[k] * std::pow(g.nodes[k], 18);
  EXPECT_NEAR(s, 2.0 / 19.0, 1e-14);
  std::vector<double> p, dp;
  for (int m = 1; m <= 5; ++m)
    for (int n = 1; n <= 5; ++n) {
      double q = 0.0;  // int Q_m Q_n / (1 - mu^2) = int (1 - mu^2) P_m' P_n'
      for (int k = 0; k < 10; ++k) {
        legendre_values(5, g.nodes[k], p, dp);
        q += g.weights[k] * (1.0 - g.nodes[k] * g.nodes[k]) * dp[m] * dp[n];
      }
      EXPECT_NEAR(q, m == n ? 2.0 * n * (n + 1) / (2 * n + 1) : 0.0, 1e-13) << m << " " << n;
    }
}

TEST(StreamingUnsteadyStokes, NoSlipAndLandauLifshitzForce) {
  for (double m2 : {0.0066, 0.5, 4.0}) {
    const UnsteadyStokes s(m2, {0.3, 1.1});
    EXPECT_LT(std::abs(s.f(1.0)), 1e-13);
    EXPECT_LT(std::abs(s.f_r(1.0)), 1e-13);
    // The wall-vorticity force and LL's closed form are independent formulas.
    EXPECT_LT(std::abs(s.force_over_6pi_eta_r() - s.force_landau_lifshitz()), 1e-12 * std::abs(s.force_landau_lifshitz()));
    // Far away the disturbance is the potential dipole A / r (the viscous part has decayed).
    const double r = 60.0 * s.delta();
    EXPECT_LT(std::abs(s.zeta(r)), 1e-15 * std::abs(s.f(r)) + 1e-20);
  }
}

// Linear regime (eps << 1): force and field against the unsteady Stokes solution to 1e-3.
TEST(StreamingSolver, LinearRegimeMatchesUnsteadyStokes) {
  for (double m2 : {1.0, 0.05}) {
    const LinearCheck c = linear_regime_errors(m2, /*modes=*/4, /*intervals=*/300, /*steps_per_period=*/400);
    EXPECT_LT(c.force_rel, 1e-3) << "M2 = " << m2;
    EXPECT_LT(c.field_rel, 1e-3) << "M2 = " << m2;
  }
}

namespace {
// The Table 1 sphere at 1 kHz (R = 4 um, glass, U0 = 0.44 m/s), coarse grid, solved once.
const StreamingReference& reference() {
  static const StreamingReference ref(SONODEM_SOURCE_DIR "/tests/data/streaming_reference.csv");
  return ref;
}
StreamingParams coarse() {
  StreamingParams p = reference().params();
  p.grid.modes = 8;
  p.grid.radial_intervals = 100;
  p.steps_per_period = 200;
  p.min_periods = p.max_periods = 6;
  return p;
}
const StreamingResult& coarse_solution() {
  static const StreamingResult res = solve_periodic_streaming(coarse());
  return res;
}
}  // namespace

TEST(StreamingSolver, MeanFieldMatchesReferenceWithinOnePercentAtEachRadius) {
  for (const auto& [r_um, err] : reference().errors_at_each_r(coarse_solution().mean))
    EXPECT_LT(err, 0.01) << "r = " << r_um << " um";
}

TEST(StreamingSolver, GridAndTimeStepConvergence) {
  // Halving h in xi (and dt) reduces the change at least threefold: second order.
  auto solve = [](int intervals, int steps) {
    StreamingParams p = coarse();
    p.grid.radial_intervals = intervals;
    p.steps_per_period = steps;
    p.min_periods = p.max_periods = 4;
    return solve_periodic_streaming(p).mean;
  };
  const MeanField a = solve(50, 100), b = solve(100, 200), c = solve(200, 400);
  const double d1 = relative_difference_at_each_r(a, c, 2.0, 70.0), d2 = relative_difference_at_each_r(b, c, 2.0, 70.0);
  EXPECT_LT(d2, 0.01) << d1;
  EXPECT_GT(d1 / d2, 3.0) << d1 << " " << d2;
  // More angular modes change the mean by far less than the tolerance.
  StreamingParams p = coarse();
  p.grid.modes = 12;
  p.min_periods = p.max_periods = 6;
  EXPECT_LT(relative_difference_at_each_r(coarse_solution().mean, solve_periodic_streaming(p).mean, 2.0, 70.0), 2e-3);
}

TEST(StreamingMeanField, DivergenceFreeAndForeAftSymmetric) {
  const MeanField& m = coarse_solution().mean;
  double umax = 0.0, div_max = 0.0, asym = 0.0;
  for (double r : {2.0, 5.0, 12.0, 30.0, 60.0}) {
    for (double th = 0.1; th < std::numbers::pi - 0.05; th += 0.2) {
      const double hr = 1e-4 * r, ht = 1e-4, s = std::sin(th);
      auto ur = [&](double rr, double tt) { return m.at(rr, std::cos(tt)).u_r; };
      auto ut = [&](double rr, double tt) { return m.at(rr, std::cos(tt)).u_theta; };
      const double d = ((r + hr) * (r + hr) * ur(r + hr, th) - (r - hr) * (r - hr) * ur(r - hr, th)) / (2 * hr * r * r) +
                       (std::sin(th + ht) * ut(r, th + ht) - std::sin(th - ht) * ut(r, th - ht)) / (2 * ht * r * s);
      const PolarVelocity v = m.at(r, std::cos(th)), w = m.at(r, -std::cos(th));
      umax = std::max(umax, std::abs(v.u_r) / r);
      div_max = std::max(div_max, std::abs(d));
      // u_s(-x) = -u_s(x): u_r even and u_theta odd about the equator.
      asym = std::max({asym, std::abs(v.u_r - w.u_r), std::abs(v.u_theta + w.u_theta)});
    }
  }
  EXPECT_LT(div_max, 1e-3 * umax);
  double scale = 0.0;
  for (double th = 0.0; th < 3.2; th += 0.1) scale = std::max(scale, std::abs(m.at(2.0, std::cos(th)).u_r));
  EXPECT_LT(asym, 2e-3 * scale);
}

// Chester and Breach's steady drag: within 2 % of its inertial part (F/F_Stokes - 1).
TEST(StreamingSolver, SteadyDragMatchesChesterBreach) {
  for (double re : {0.1, 0.2}) {
    const double f = sonodem::test::steady_drag_ratio(re, 16, 300, 1000.0, 5.0, 1200.0 / re);
    const double cb = sonodem::test::chester_breach_ratio(re);
    EXPECT_NEAR((f - 1.0) / (cb - 1.0), 1.0, 0.02) << "Re = " << re << ": F/F_Stokes = " << f;
  }
}
