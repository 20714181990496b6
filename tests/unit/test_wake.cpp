// docs/model.md sections 5 and 11: the wake field, its divergence per convention, on-axis and upstream
// values, and the vectorised gather kernel against the reference form.
#include <gtest/gtest.h>

#include <random>

#include "helpers.hpp"

using namespace sonodem;
using namespace sonodem::test;

namespace {
const Drag kOseen = Drag::make(DragLaw::oseen, Gas{});
const WakeSource kSource = make_wake_source({0.3, 0.1, -0.05}, 4e-6, kOseen);

double divergence(const Vec3& r, double sigma) {
  const double h = 1e-5 * norm(r);
  auto w = [&](const Vec3& p) { return wake_velocity(p, kSource, sigma); };
  return (w(r + Vec3{h, 0, 0}).x - w(r - Vec3{h, 0, 0}).x + w(r + Vec3{0, h, 0}).y - w(r - Vec3{0, h, 0}).y +
          w(r + Vec3{0, 0, h}).z - w(r - Vec3{0, 0, h}).z) / (2 * h);
}

// Points at k r from 0.05 to 20 in random directions.
std::vector<Vec3> sample_points(int n) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(std::log(0.05), std::log(20.0));
  std::vector<Vec3> pts;
  for (int k = 0; k < n; ++k) {
    Vec3 d{g(rng), g(rng), g(rng)};
    pts.push_back(std::exp(u(rng)) / kSource.k / norm(d) * d);
  }
  return pts;
}
}  // namespace

TEST(Wake, SourceStrength) {
  const Gas air;
  const double nu = air.kinematic_viscosity(), r = 4e-6, speed = 0.35;
  const WakeSource s = make_wake_source({0, 0, speed}, r, kOseen);
  EXPECT_NEAR(s.k, speed / (2 * nu), 1e-9 * s.k);
  EXPECT_NEAR(s.a0, 1.5 * nu * r * (1 + 3 * r * speed / (8 * nu)), 1e-20);
  EXPECT_NEAR(make_wake_source({0, 0, speed}, r, Drag::make(DragLaw::stokes, air)).a0, 1.5 * nu * r, 1e-20);
  EXPECT_EQ(make_wake_source({1e-13, 0, 0}, r, kOseen).a0, 0.0);  // below 1e-12 m/s: no wake
}

TEST(Wake, OseenConventionIsDivergenceFree) {
  for (const Vec3& r : sample_points(200)) {
    const double scale = norm(wake_velocity(r, kSource, +1.0)) / norm(r);
    EXPECT_LT(std::abs(divergence(r, +1.0)), 1e-5 * scale) << "at k r = " << kSource.k * norm(r);
  }
}

TEST(Wake, PaperConventionIsNotDivergenceFree) {
  double worst = 0.0;
  for (const Vec3& r : sample_points(200))
    worst = std::max(worst, std::abs(divergence(r, -1.0)) / (norm(wake_velocity(r, kSource, -1.0)) / norm(r)));
  EXPECT_GT(worst, 0.1);
}

TEST(Wake, OnAxisDeficitAndUpstreamSource) {
  for (double sigma : {-1.0, 1.0})
    for (double kr : {0.01, 0.5, 3.0, 40.0}) {
      const double r = kr / kSource.k;
      const Vec3 down = wake_velocity(r * kSource.e_u, kSource, sigma);
      const Vec3 expect_down = -2.0 * kSource.k * kSource.a0 / r * kSource.e_u;
      EXPECT_NEAR(norm(down - expect_down), 0.0, 1e-12 * norm(expect_down));
      const Vec3 up = wake_velocity(-r * kSource.e_u, kSource, sigma);
      const Vec3 expect_up = kSource.a0 / (r * r) * (1.0 - std::exp(-2.0 * kr)) * (-1.0 * kSource.e_u);
      EXPECT_NEAR(norm(up - expect_up), 0.0, 1e-12 * norm(expect_up));
    }
}

TEST(Wake, VanishesContinuouslyWithTheSlip) {
  // For k r << 1 the field is linear in |U_j|: w ~ -2 A0 k cos_t / r.
  const Vec3 r{30e-6, 20e-6, -10e-6};
  auto w = [&](double speed) { return norm(wake_velocity(r, make_wake_source({speed, 0, 0}, 4e-6, kOseen), -1.0)); };
  for (double speed : {1e-4, 1e-6, 1e-8}) EXPECT_NEAR(w(speed) / w(100 * speed), 0.01, 2e-4) << speed;
  EXPECT_LT(w(1e-11), 1e-11);
}

TEST(Wake, GatherKernelMatchesReferenceForm) {
  // Random particles, slips and positions, including pairs at tiny k r(1 - cos) where the kernel
  // uses its series for 1 - E.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> pos(-300e-6, 300e-6), vel(-0.5, 0.5);
  Particles p;
  for (int i = 0; i < 40; ++i) p.push_back({pos(rng), pos(rng), pos(rng)}, {vel(rng), vel(rng), vel(rng)}, 2e-6, 2400, i);
  p.push_back({0, 0, 0}, {-0.3, 0, 0}, 2e-6, 2400, 40);
  p.push_back({1e-4, 1e-9, 0}, {-0.3, 0, 0}, 2e-6, 2400, 41);  // nearly on the wake axis of 40
  for (double sigma : {-1.0, 1.0}) {
    PhysicsSet ps = bare_physics(1000.0, 0.0, DragLaw::oseen);
    ps.effects.push_back(std::make_unique<Wake>(WakeParams{sigma > 0 ? TangentialConvention::oseen : TangentialConvention::paper, 0.0}));
    Simulation sim(p, Box::open(), std::move(ps), IntegratorKind::exponential, 1e-6);
    sim.evaluate(0.0);
    for (std::size_t i = 0; i < p.size(); ++i) {
      Vec3 ref;
      for (std::size_t j = 0; j < p.size(); ++j)
        if (j != i) ref += wake_velocity(p.position(i) - p.position(j), make_wake_source(-1.0 * p.velocity(j), 2e-6, kOseen), sigma);
      const Vec3 got{sim.rates().ux[i], sim.rates().uy[i], sim.rates().uz[i]};  // u_ac = 0: u* = w
      EXPECT_NEAR(norm(got - ref), 0.0, 1e-12 * norm(ref)) << "particle " << i;
    }
  }
}

TEST(Wake, ShortRowsMatchTheReferenceFormOnEitherPath) {
  // Rows of one partner take the reference form, rows of 2-7 the vector kernel on a partly filled
  // vector (masked lanes reading the next row's entries): both agree with the pair-by-pair sum.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pos(-200e-6, 200e-6), vel(-0.5, 0.5);
  for (int n = 2; n <= 9; ++n) {
    Particles p;
    for (int i = 0; i < n; ++i) p.push_back({pos(rng), pos(rng), pos(rng)}, {vel(rng), vel(rng), vel(rng)}, 2e-6, 2400, i);
    PhysicsSet ps = bare_physics(1000.0, 0.0, DragLaw::oseen);
    ps.effects.push_back(std::make_unique<Wake>(WakeParams{TangentialConvention::paper, 0.0}));
    Simulation sim(p, Box::open(), std::move(ps), IntegratorKind::exponential, 1e-6);
    sim.evaluate(0.0);
    for (int i = 0; i < n; ++i) {
      Vec3 ref;
      for (int j = 0; j < n; ++j)
        if (j != i) ref += wake_velocity(p.position(i) - p.position(j), make_wake_source(-1.0 * p.velocity(j), 2e-6, kOseen), -1.0);
      const Vec3 got{sim.rates().ux[i], sim.rates().uy[i], sim.rates().uz[i]};
      EXPECT_GT(norm(ref), 0.0);
      EXPECT_NEAR(norm(got - ref), 0.0, 1e-12 * norm(ref)) << n << " particles, particle " << i;
    }
    EXPECT_EQ(sim.counters().pair_evaluations, static_cast<std::uint64_t>(n * (n - 1)));
  }
}

TEST(Wake, CutoffDropsDistantSources) {
  Particles p;
  p.push_back({0, 0, 0}, {-0.3, 0, 0}, 2e-6, 2400, 0);
  p.push_back({-50e-6, 0, 0}, {-0.3, 0, 0}, 2e-6, 2400, 1);
  p.push_back({-500e-6, 0, 0}, {-0.3, 0, 0}, 2e-6, 2400, 2);
  PhysicsSet ps = bare_physics(1000.0, 0.0, DragLaw::oseen);
  ps.effects.push_back(std::make_unique<Wake>(WakeParams{TangentialConvention::paper, 100e-6}));
  Simulation sim(p, Box::open(), std::move(ps), IntegratorKind::exponential, 1e-6);
  sim.evaluate(0.0);
  const Vec3 only_near = wake_velocity(p.position(0) - p.position(1), make_wake_source({0.3, 0, 0}, 2e-6, kOseen), -1.0);
  EXPECT_NEAR(sim.rates().ux[0], only_near.x, 1e-15);
  EXPECT_EQ(sim.counters().pair_evaluations, 2u);  // 0-1 and 1-0; 2 is 450 um and 500 um away
}
