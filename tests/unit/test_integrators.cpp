// docs/model.md section 7: the exponential and velocity-Verlet schemes converge to each other as the
// number of steps per period grows.
#include <gtest/gtest.h>

#include <cstdio>

#include "cases/pair.hpp"
#include "io/config.hpp"

using namespace sonodem;

namespace {
// Pair of Table 1 row 2 (700 Hz, 259 um, 23 deg), 8 ms, both particles' end positions.
std::vector<double> end_state(const std::string& scheme, int steps_per_period) {
  CaseDef def = load_case(SONODEM_SOURCE_DIR "/examples/gonzalez2003/pairs.toml",
                          {"pair.separation=259e-6", "pair.angle=23", "integrator.scheme=" + scheme,
                           "integrator.steps_per_period=" + std::to_string(steps_per_period)});
  Simulation sim = make_pair_simulation(def);
  sim.run_until(8e-3);
  const Particles& p = sim.particles();
  return {p.x[1] - p.x[0], p.z[1] - p.z[0], p.vx[1], p.vz[1]};
}
}  // namespace

TEST(Integrators, ExponentialAndVerletConverge) {
  std::vector<double> gaps;
  for (int n : {50, 100, 200, 400, 800}) {
    const auto a = end_state("exponential", n), b = end_state("verlet", n);
    gaps.push_back(std::hypot(a[0] - b[0], a[1] - b[1]));
    std::printf("n = %d: |exponential - verlet| = %.3e m\n", n, gaps.back());
  }
  for (std::size_t k = 1; k < gaps.size(); ++k) EXPECT_LT(gaps[k], 0.6 * gaps[k - 1]) << "at refinement " << k;
  // Both are first order in the velocity-dependent coupling (rates frozen at one evaluation).
  EXPECT_LT(gaps.back(), 5e-8);  // [m], 0.02 % of the 259 um separation
}

TEST(Integrators, AgglomerationTimeConvergesWithStepsPerPeriod) {
  auto t_agg = [](const std::string& scheme, int n) {
    return run_pair(load_case(SONODEM_SOURCE_DIR "/examples/gonzalez2003/pairs.toml",
                              {"pair.separation=259e-6", "pair.angle=23", "integrator.scheme=" + scheme,
                               "integrator.steps_per_period=" + std::to_string(n)}))
        .t_agg_s;
  };
  const double reference = t_agg("exponential", 4000);
  const double at250 = t_agg("exponential", 250), at1000 = t_agg("exponential", 1000);
  EXPECT_LT(std::abs(at1000 - reference), 0.4 * std::abs(at250 - reference));
  EXPECT_LT(std::abs(at250 - reference), 0.01 * reference);  // n = 250 is within 1 %
  EXPECT_LT(std::abs(t_agg("verlet", 4000) - reference), 1e-3 * reference);
}
