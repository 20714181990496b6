// MODEL.md section 6: mutual radiation pressure obeys Newton's third law, repels on the
// acoustic axis, attracts side by side, and falls off as 1/r^4.
#include <gtest/gtest.h>

#include "helpers.hpp"
#include "physics/radiation_pressure.hpp"

using namespace sonodem;
using namespace sonodem::test;

namespace {
double coupling(double r_m, double r_n) {
  const Gas air;
  const double omega = 2 * kPi * 1000.0, u0 = 0.44;
  return radiation_pressure_coupling(air.density, r_m, r_n,
                                     u0 * relative_oscillation(omega, relaxation_time(r_m, 2400, air)),
                                     u0 * relative_oscillation(omega, relaxation_time(r_n, 2400, air)));
}
}  // namespace

TEST(RadiationPressure, CouplingIsPositiveForSimilarParticles) {
  EXPECT_GT(coupling(4e-6, 4e-6), 0.0);
  EXPECT_GT(coupling(1e-6, 4e-6), 0.0);
  EXPECT_DOUBLE_EQ(coupling(1e-6, 4e-6), coupling(4e-6, 1e-6));
}

TEST(RadiationPressure, NewtonsThirdLaw) {
  const double k = coupling(2e-6, 5e-6);
  for (const Vec3& r : {Vec3{100e-6, 0, 0}, Vec3{30e-6, 40e-6, -20e-6}, Vec3{0, 0, 70e-6}}) {
    const Vec3 sum = radiation_pressure_force(r, k) + radiation_pressure_force(-1.0 * r, k);
    EXPECT_LT(norm(sum), 1e-14 * norm(radiation_pressure_force(r, k)));
  }
  // Through the effect and the simulation loop as well.
  PhysicsSet ps = bare_physics(1000.0, 0.44);
  ps.effects.push_back(std::make_unique<RadiationPressure>());
  Particles p;
  p.push_back({0, 0, 0}, {}, 2e-6, 2400, 0);
  p.push_back({30e-6, 10e-6, 20e-6}, {}, 5e-6, 2400, 1);
  Simulation sim(p, Box::open(), std::move(ps), IntegratorKind::exponential, 1e-6);
  sim.evaluate(0.0);
  const Vec3 f0 = p.mass(0) * Vec3{sim.rates().ax[0], sim.rates().ay[0], sim.rates().az[0]};
  const Vec3 f1 = p.mass(1) * Vec3{sim.rates().ax[1], sim.rates().ay[1], sim.rates().az[1]};
  EXPECT_GT(norm(f0), 0.0);
  EXPECT_LT(norm(f0 + f1), 1e-12 * norm(f0));
}

TEST(RadiationPressure, RepulsiveOnAxisAttractiveSideBySide) {
  const double k = coupling(4e-6, 4e-6), r = 50e-6;
  const Vec3 on_axis{r, 0, 0};
  EXPECT_GT(dot(radiation_pressure_force(on_axis, k), on_axis), 0.0);  // pushes m away from n
  for (const Vec3& side : {Vec3{0, r, 0}, Vec3{0, 0, r}}) EXPECT_LT(dot(radiation_pressure_force(side, k), side), 0.0);
  // The radial part changes sign at 3 cos^2 = 1, 54.7 degrees from the axis.
  const double edge = std::acos(1.0 / std::sqrt(3.0));
  for (double theta : {edge - 0.01, edge + 0.01}) {
    const Vec3 d{r * std::cos(theta), 0, r * std::sin(theta)};
    const double radial = dot(radiation_pressure_force(d, k), d);
    EXPECT_EQ(radial > 0.0, theta < edge) << theta;
  }
}

TEST(RadiationPressure, FallsOffAsInverseFourthPower) {
  const double k = coupling(4e-6, 3e-6);
  const Vec3 d{20e-6, 15e-6, 7e-6};
  const Vec3 near = radiation_pressure_force(d, k), far = radiation_pressure_force(2.0 * d, k);
  EXPECT_NEAR(norm(near) / norm(far), 16.0, 1e-10);
  EXPECT_NEAR(norm(near - 16.0 * far), 0.0, 1e-12 * norm(near));  // same direction
}

TEST(RadiationPressure, CutoffLeavesOutDistantPairs) {
  auto force_on_0 = [](double cutoff) {
    PhysicsSet ps = bare_physics(1000.0, 0.44);
    ps.effects.push_back(std::make_unique<RadiationPressure>(cutoff));
    Particles p;
    p.push_back({0, 0, 0}, {}, 2e-6, 2400, 0);
    p.push_back({30e-6, 0, 0}, {}, 2e-6, 2400, 1);
    p.push_back({-90e-6, 0, 0}, {}, 2e-6, 2400, 2);
    Simulation sim(p, Box::open(), std::move(ps), IntegratorKind::exponential, 1e-6);
    sim.evaluate(0.0);
    return p.mass(0) * sim.rates().ax[0];
  };
  const double k = coupling(2e-6, 2e-6);
  EXPECT_NEAR(force_on_0(50e-6), radiation_pressure_force({-30e-6, 0, 0}, k).x, 1e-25);
  EXPECT_NEAR(force_on_0(0.0),
              radiation_pressure_force({-30e-6, 0, 0}, k).x + radiation_pressure_force({90e-6, 0, 0}, k).x, 1e-25);
}
