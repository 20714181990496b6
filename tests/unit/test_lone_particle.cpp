// docs/model.md section 11: a lone Stokes particle oscillates with amplitude ratio
// 1/sqrt(1 + (omega tau)^2) and phase lag atan(omega tau), and settles at tau g (1 - rho_g/rho_p).
#include <gtest/gtest.h>

#include <cmath>

#include "helpers.hpp"

using namespace sonodem;
using namespace sonodem::test;

namespace {
struct Harmonic {
  double ratio, lag;  // amplitude ratio to U0 [-], phase lag [rad]
};

// Projects v_x on sin and cos over the last `periods` periods of a run of `total` periods.
Harmonic measure(Simulation& sim, double u0, int total, int periods) {
  const double omega = sim.physics().field.omega(), T = sim.physics().field.period();
  sim.run_until((total - periods) * T);
  double a = 0.0, b = 0.0;
  const auto steps = static_cast<int>(std::llround(periods * T / sim.dt()));
  for (int k = 0; k < steps; ++k) {
    sim.step();
    const double t = sim.time(), v = sim.particles().vx[0];
    a += v * std::sin(omega * t);
    b += v * std::cos(omega * t);
  }
  a *= 2.0 / steps;
  b *= 2.0 / steps;
  return {std::hypot(a, b) / u0, -std::atan2(b, a)};
}
}  // namespace

class LoneParticle : public ::testing::TestWithParam<IntegratorKind> {
 protected:
  // Velocity Verlet evaluates the drag at the half-step velocity: first order in dt/tau
  // (dt/tau = 0.007 here), the exponential scheme integrates the linear drag exactly.
  double tolerance() const { return GetParam() == IntegratorKind::verlet ? 2e-3 : 2e-5; }
};

TEST_P(LoneParticle, AmplitudeRatioAndPhaseLagFromRest) {
  const double f = 5000.0, u0 = 0.44, radius = 1.0e-6, density = 2400.0;
  Simulation sim = one_particle(bare_physics(f, u0), radius, density, {}, GetParam(), 1000);
  const double wt = sim.physics().field.omega() * relaxation_time(radius, density, air());
  const Harmonic h = measure(sim, u0, 60, 10);  // 60 periods = 12 ms, over 400 relaxation times
  EXPECT_NEAR(h.ratio, 1.0 / std::sqrt(1.0 + wt * wt), tolerance());
  EXPECT_NEAR(h.lag, std::atan(wt), 10 * tolerance());
}

TEST_P(LoneParticle, StartsOnItsPeriodicState) {
  // Started with the formula of docs/model.md section 9, the first period already has the final
  // amplitude: no transient.
  const double f = 700.0, u0 = 0.44, radius = 4.0e-6, density = 2400.0;
  PhysicsSet ps = bare_physics(f, u0);
  const Vec3 v0 = initial_velocity(ps, radius, density);
  Simulation sim = one_particle(std::move(ps), radius, density, v0, GetParam(), 1000);
  const double wt = sim.physics().field.omega() * relaxation_time(radius, density, air());
  const Harmonic h = measure(sim, u0, 1, 1);
  EXPECT_NEAR(h.ratio, 1.0 / std::sqrt(1.0 + wt * wt), 5 * tolerance());
  EXPECT_NEAR(h.lag, std::atan(wt), 50 * tolerance());
}

TEST_P(LoneParticle, SettlingSpeed) {
  const double radius = 2.0e-6, density = 2400.0;
  PhysicsSet ps = bare_physics(1000.0, 0.44);
  ps.effects.push_back(std::make_unique<BodyForces>(BodyForceParams{}, ps.gas));
  Simulation sim = one_particle(std::move(ps), radius, density, {}, GetParam(), 250);
  const double tau = relaxation_time(radius, density, air());
  sim.run_until(60.0 * tau);
  EXPECT_NEAR(sim.particles().vz[0], -tau * 9.81 * (1.0 - air().density / density), 1e-9);
  EXPECT_NEAR(settling_speed(radius, density, air(), 9.81), tau * 9.81 * (1.0 - air().density / density), 1e-15);
}

INSTANTIATE_TEST_SUITE_P(BothIntegrators, LoneParticle,
                         ::testing::Values(IntegratorKind::exponential, IntegratorKind::verlet),
                         [](const auto& info) { return info.param == IntegratorKind::verlet ? "verlet" : "exponential"; });
