// docs/model.md 5.2 at full resolution (about a minute): `make validate-streaming`.
// The tolerances are those of issue 9: linear regime 1e-3, steady drag within 2 % of the
// inertial part of Chester and Breach's expansion, mean field within 1 % of max |u_r| at each r.
#include <gtest/gtest.h>

#include "../unit/streaming_helpers.hpp"
#include "physics/streaming_wake.hpp"
#include "streaming/streaming_table.hpp"

using namespace sonodem::streaming;
using namespace sonodem::test;

TEST(StreamingFull, LinearRegimeMatchesUnsteadyStokes) {
  for (double m2 : {0.0066, 0.1, 1.0, 10.0}) {
    const LinearCheck c = linear_regime_errors(m2, 4, 600, 800);
    std::printf("linear regime M2 = %g: force %.2e, field %.2e\n", m2, c.force_rel, c.field_rel);
    EXPECT_LT(c.force_rel, 1e-3);
    EXPECT_LT(c.field_rel, 1e-3);
  }
}

TEST(StreamingFull, SteadyDragMatchesChesterBreach) {
  for (double re : {0.1, 0.2}) {
    const double f = steady_drag_ratio(re, 24, 400, 1000.0, 2.0, 2000.0 / re);
    const double cb = chester_breach_ratio(re);
    std::printf("steady drag Re = %g: F/F_Stokes = %.6f, Chester-Breach %.6f, inertial part %.4f of CB's\n", re, f, cb,
                (f - 1.0) / (cb - 1.0));
    EXPECT_NEAR((f - 1.0) / (cb - 1.0), 1.0, 0.02);
  }
}

TEST(StreamingFull, MeanFieldMatchesReference) {
  const StreamingReference ref(SONODEM_SOURCE_DIR "/tests/data/streaming_reference.csv");
  StreamingParams p = ref.params();
  p.grid.modes = 16;
  p.grid.radial_intervals = 300;
  p.steps_per_period = 400;
  p.min_periods = 10;
  p.max_periods = 60;
  p.tol = 1e-3;
  p.r_check = 70.0;
  const StreamingResult res = solve_periodic_streaming(p);
  std::printf("reference case: eps = %.3f, M2 = %.4e, %d periods, last change %.2e\n", p.eps, p.m2, res.periods,
              res.last_change);
  for (const auto& [r_um, err] : ref.errors_at_each_r(res.mean)) {
    std::printf("  r = %5.0f um: max |u - u_ref| = %.3f %% of max |u_r|\n", r_um, 100.0 * err);
    EXPECT_LT(err, 0.01) << r_um;
  }
}

// The table between its nodes against direct solves (finer grid, tighter periodic tolerance):
// the error at each r (2 R <= r <= 10 delta) relative to max |u| on that sphere.
TEST(StreamingFull, TableInterpolationErrorBetweenNodes) {
  const auto table = sonodem::default_streaming_table();
  for (const auto& [eps, m2] : {std::pair{8.5, 1e-3}, std::pair{6.0, 3.2e-3}, std::pair{8.5, 1.5e-3}}) {
    const double delta = std::sqrt(2.0 / m2), w_re = 2.0 * eps * eps * m2;
    const NormalisedStreaming ns(table->modes_at(eps, m2), table->eta_min(), table->eta_step());
    StreamingParams p;
    p.eps = eps;
    p.m2 = m2;
    p.grid.modes = 12;
    p.grid.xi_max = std::log(std::max(1000.0, 100.0 * delta));
    p.grid.radial_intervals = static_cast<int>(p.grid.xi_max / 0.03);
    p.steps_per_period = 400;
    p.max_periods = 80;
    p.tol = 5e-4;
    p.r_check = 10.0 * delta;
    const StreamingResult res = solve_periodic_streaming(p);
    double worst = 0.0;
    for (double xi = std::log(2.0); xi <= std::log(10.0 * delta); xi += 0.05) {
      const double r = std::exp(xi);
      double d = 0.0, scale = 0.0;
      for (int k = 0; k <= 36; ++k) {
        const double mu = std::cos(std::numbers::pi * k / 36.0);
        const PolarVelocity u = res.mean.at(r, mu), v = ns.at(r / delta, mu);
        d = std::max({d, std::abs(u.u_r - w_re * v.u_r), std::abs(u.u_theta - w_re * v.u_theta)});
        scale = std::max({scale, std::abs(u.u_r), std::abs(u.u_theta)});
      }
      worst = std::max(worst, d / scale);
    }
    std::printf("table at eps = %g, M2 = %g: interpolation error %.2f %% (direct solve: %d periods)\n", eps, m2,
                100.0 * worst, res.periods);
    EXPECT_LT(worst, 0.025);
  }
}
