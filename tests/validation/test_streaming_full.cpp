// docs/model.md 5.2 at full resolution (about a minute): `make validate-streaming`.
// The tolerances are those of issue 9: linear regime 1e-3, steady drag within 2 % of the
// inertial part of Chester and Breach's expansion, mean field within 1 % of max |u_r| at each r.
#include <gtest/gtest.h>

#include "../unit/streaming_helpers.hpp"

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
