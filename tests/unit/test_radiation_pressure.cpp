// docs/model.md 6: mutual radiation pressure. The viscous form (6.1) against its limits (r >> delta,
// r << delta), Newton's third law for identical particles, non-reciprocity for unlike ones, the
// series of its radial factors; the inviscid form (6.2) as 6.1's far field with inviscid strengths;
// both through the effect and the simulation loop, with the cutoff.
#include <gtest/gtest.h>

#include "helpers.hpp"
#include "physics/radiation_pressure.hpp"
#include "physics/radiation_viscous_kernel.hpp"

#include <random>

using namespace sonodem;
using namespace sonodem::test;

namespace {
using cd = std::complex<double>;
constexpr double kF = 1000.0, kU0 = 0.44, kRho = 2400.0;  // the pair experiment at 1 kHz
const double kOmega = 2 * kPi * kF;

cd slip(double radius) { return kU0 * relative_oscillation(kOmega, relaxation_time(radius, kRho, air())); }

ViscousRadiation viscous(double sound_speed = 343.0) {
  Gas g = air();
  g.sound_speed = sound_speed;
  return {RadiationMedium::make(g, kOmega)};
}
InviscidRadiation inviscid() { return {RadiationMedium::make(air(), kOmega)}; }

double coupling(double r_m, double r_n) { return radiation_pressure_coupling(air().density, r_m, r_n, slip(r_m), slip(r_n)); }

Vec3 at(double r, double theta) { return {r * std::cos(theta), 0.0, r * std::sin(theta)}; }
double radial(const Vec3& f, const Vec3& r) { return dot(f, r) / norm(r); }

Simulation two_particles(std::unique_ptr<Effect> effect, double r1, const Vec3& x2, double r2) {
  PhysicsSet ps = bare_physics(kF, kU0);
  ps.effects.push_back(std::move(effect));
  Particles p;
  p.push_back({0, 0, 0}, {}, r1, kRho, 0);
  p.push_back(x2, {}, r2, kRho, 1);
  return Simulation(p, Box::open(), std::move(ps), IntegratorKind::exponential, 1e-6);
}
Vec3 force_on(const Simulation& sim, std::size_t i) {
  return sim.particles().mass(i) * Vec3{sim.rates().ax[i], sim.rates().ay[i], sim.rates().az[i]};
}
}  // namespace

TEST(RadiationSeries, MatchesTheDirectFormWhereBothAreAccurate) {
  // At |x| ~ 1 neither form cancels badly: the series and the closed form agree to rounding.
  for (cd x : {cd(-0.7, 0.7), cd(0.0, 0.9), cd(-0.99, 0.05)}) {
    const cd h = std::exp(x) * (1.0 - x + x * x / 3.0) - 1.0;
    const cd q = std::exp(x) * (1.0 - x + x * x / 2.0 - x * x * x / 6.0) - 1.0;
    EXPECT_LT(std::abs(h_minus_one(x) - h), 1e-14) << x;
    EXPECT_LT(std::abs(q_minus_one(x) - q), 1e-14) << x;
  }
  // Leading terms at small x: h - 1 = -x^2/6 + x^4/24 + x^5/45, q - 1 = -x^4/24 - x^5/30, with
  // x = i K r = (i - 1) r / delta; the direct form would have lost all digits here.
  const cd x(-1e-3, 1e-3);
  EXPECT_LT(std::abs(h_minus_one(x) - (-x * x / 6.0 + std::pow(x, 4) / 24.0 + std::pow(x, 5) / 45.0)),
            std::abs(std::pow(x, 6)));
  EXPECT_LT(std::abs(q_minus_one(x) - (-std::pow(x, 4) / 24.0 - std::pow(x, 5) / 30.0)), std::abs(std::pow(x, 6)));
}

TEST(ViscousRadiation, FarFieldIsTheInviscidStructureWithViscousStrengths) {
  // r >> delta: the twin-vortex term has decayed; with k_a r -> 0 (a very stiff gas) the force is
  // 3 Re(conj D_m D_n)(3c^2 - 1) / (8 pi omega^2 rho_g r^4) radially, 3 K' sin(2 theta) / r^4 around.
  const ViscousRadiation v = viscous(1e12);
  const double delta = v.medium.delta, r = 40.0 * delta;
  const cd dm = v.strength(4e-6, slip(4e-6)), dn = v.strength(2e-6, slip(2e-6));
  const double k3 = 3.0 * std::real(std::conj(dm) * dn) / (8.0 * kPi * kOmega * kOmega * air().density);
  for (double theta : {0.0, 0.4, 1.2, 2.5}) {
    const Vec3 d = at(r, theta);
    const double c = std::cos(theta);
    const Vec3 f = v.force(d, dm, dn);
    EXPECT_NEAR(radial(f, d), k3 * (3 * c * c - 1) / std::pow(r, 4), 1e-9 * std::abs(k3) / std::pow(r, 4)) << theta;
    const Vec3 e_theta{-std::sin(theta), 0.0, std::cos(theta)};
    EXPECT_NEAR(dot(f, e_theta), k3 * std::sin(2 * theta) / std::pow(r, 4), 1e-9 * std::abs(k3) / std::pow(r, 4));
  }
  // The real sound speed only adds corrections of order (k_a r)^2.
  const double ka_r = v.medium.omega / 343.0 * r;
  const Vec3 real = viscous().force(at(r, 0.0), dm, dn), stiff = v.force(at(r, 0.0), dm, dn);
  EXPECT_NEAR(real.x / stiff.x, 1.0, 2.0 * ka_r * ka_r);
}

TEST(ViscousRadiation, NearFieldOfIdenticalParticlesStaysFinite) {
  // r << delta: f_r -> (9 pi / 16) rho_g R^2 |W|^2 (3c^2 - 1); the next term is of order r/delta.
  const ViscousRadiation v = viscous(1e12);
  const double R = 4e-6;
  const cd w = slip(R), d = v.strength(R, w);
  const double limit_axis = 9.0 * kPi / 16.0 * air().density * R * R * std::norm(w) * 2.0;
  for (double ratio : {1e-2, 1e-3, 1e-4}) {
    for (double theta : {0.0, 0.3, kPi / 2}) {
      const double c = std::cos(theta);
      const double expect = limit_axis / 2.0 * (3 * c * c - 1);
      const Vec3 x = at(ratio * v.medium.delta, theta);
      EXPECT_NEAR(radial(v.force(x, d, d), x), expect, 0.6 * ratio * limit_axis + 1e-25) << ratio << " " << theta;
    }
  }
  // docs/model.md's figure for the pair experiment: 1.18e-11 N on the axis at 1 kHz.
  EXPECT_NEAR(limit_axis, 1.18e-11, 0.005e-11);
}

TEST(ViscousRadiation, NearFieldOfUnlikeParticlesGrowsAsInverseSquare) {
  // r << delta: the x^2 term of h - 1 survives the real part when conj(D_m) D_n is complex, so
  // f_r -> (3c^2 - 1) Im(conj(D_m) D_n) / (16 pi eta omega r^2); the tangential part stays finite.
  const ViscousRadiation v = viscous(1e12);
  const double R_m = 1e-6, R_n = 4e-6;
  const cd d_m = v.strength(R_m, slip(R_m)), d_n = v.strength(R_n, slip(R_n));
  const double k = std::imag(std::conj(d_m) * d_n) / (16.0 * kPi * air().viscosity * kOmega);
  ASSERT_GT(std::abs(k), 0.0);
  for (double ratio : {1e-2, 1e-3, 1e-4})
    for (double theta : {0.0, 0.3, kPi / 2}) {
      const double c = std::cos(theta), r = ratio * v.medium.delta;
      const Vec3 x = at(r, theta), f = v.force(x, d_m, d_n);
      EXPECT_NEAR(radial(f, x) * r * r, k * (3 * c * c - 1), 2.0 * ratio * std::abs(k)) << ratio << " " << theta;
    }
  // Identical particles have no such term: at delta/1000 their force is 1e-4 of this one's.
  const Vec3 x = at(1e-3 * v.medium.delta, 0.0);
  EXPECT_LT(norm(v.force(x, d_m, d_m)), 1e-3 * norm(v.force(x, d_m, d_n)));
}

TEST(ViscousRadiation, NewtonsThirdLawForIdenticalParticlesOnly) {
  const ViscousRadiation v = viscous();
  const cd d4 = v.strength(4e-6, slip(4e-6)), d1 = v.strength(1e-6, slip(1e-6));
  for (const Vec3& r : {Vec3{100e-6, 0, 0}, Vec3{30e-6, 40e-6, -20e-6}, Vec3{0, 0, 70e-6}, Vec3{9e-6, 1e-6, 2e-6}}) {
    const Vec3 f = v.force(r, d4, d4), back = v.force(-1.0 * r, d4, d4);
    EXPECT_LT(norm(f + back), 1e-13 * norm(f)) << r.x;
  }
  // Unlike particles: each uses its own conj(D_m), and the pair force is not reciprocal.
  const Vec3 r{60e-6, 0, 30e-6};
  const Vec3 on_big = v.force(r, d4, d1), on_small = v.force(-1.0 * r, d1, d4);
  EXPECT_GT(norm(on_big + on_small), 1e-3 * norm(on_big));
}

TEST(ViscousRadiation, RepelsNearTheAxisAndTurnsPairsAsDocumented) {
  const ViscousRadiation v = viscous();
  const double delta = v.medium.delta;
  const cd d = v.strength(4e-6, slip(4e-6));
  const double edge = std::acos(1.0 / std::sqrt(3.0));  // 54.7 degrees
  for (double r : {0.2 * delta, 1.0 * delta, 5.0 * delta}) {
    const Vec3 inside = at(r, edge - 0.02), outside = at(r, edge + 0.02);
    EXPECT_GT(radial(v.force(inside, d, d), inside), 0.0) << r / delta;
    EXPECT_LT(radial(v.force(outside, d, d), outside), 0.0) << r / delta;
  }
  // The tangential part turns pairs toward the axis below about 2.1 delta and away beyond.
  const double theta = 0.6;
  const Vec3 e_theta{-std::sin(theta), 0.0, std::cos(theta)};
  EXPECT_LT(dot(v.force(at(1.5 * delta, theta), d, d), e_theta), 0.0);
  EXPECT_GT(dot(v.force(at(3.0 * delta, theta), d, d), e_theta), 0.0);
}

TEST(ViscousRadiation, StrongerThanInviscidByOrdersOfMagnitude) {
  const double R = 4e-6, r = 140e-6;
  const cd w = slip(R);
  const ViscousRadiation v = viscous();
  const InviscidRadiation iv = inviscid();
  const double ratio = norm(v.force(at(r, 0.0), v.strength(R, w), v.strength(R, w))) /
                       norm(iv.force(at(r, 0.0), iv.strength(R, w), iv.strength(R, w)));
  EXPECT_GT(ratio, 1e4);
  EXPECT_LT(ratio, 1e6);
}

TEST(InviscidRadiation, IsTheFarFieldStructureWithInviscidStrengths) {
  // 6.2 = 6.1's far-field structure with D = -2 pi i omega rho_g R^3 W and G = 0.
  const InviscidRadiation iv = inviscid();
  for (const Vec3& r : {Vec3{100e-6, 0, 0}, Vec3{30e-6, 40e-6, -20e-6}, Vec3{0, 0, 70e-6}}) {
    const Vec3 f = iv.force(r, iv.strength(2e-6, slip(2e-6)), iv.strength(5e-6, slip(5e-6)));
    const Vec3 ref = radiation_pressure_force(r, coupling(2e-6, 5e-6));
    EXPECT_LT(norm(f - ref), 1e-12 * norm(ref));
  }
}

TEST(InviscidRadiation, SignPatternAndInverseFourthPower) {
  const double k = coupling(4e-6, 3e-6);
  EXPECT_GT(k, 0.0);
  const Vec3 on_axis{50e-6, 0, 0};
  EXPECT_GT(dot(radiation_pressure_force(on_axis, k), on_axis), 0.0);  // pushes m away from n
  for (const Vec3& side : {Vec3{0, 50e-6, 0}, Vec3{0, 0, 50e-6}})
    EXPECT_LT(dot(radiation_pressure_force(side, k), side), 0.0);
  const Vec3 d{20e-6, 15e-6, 7e-6};
  const Vec3 near = radiation_pressure_force(d, k), far = radiation_pressure_force(2.0 * d, k);
  EXPECT_NEAR(norm(near - 16.0 * far), 0.0, 1e-12 * norm(near));
}

TEST(RadiationPressureEffect, BothFormsThroughTheLoopWithNewtonsThirdLaw) {
  for (const char* model : {"viscous", "inviscid"}) {
    auto sim = two_particles(make_radiation_pressure(model, air(), kOmega, 0.0), 4e-6, {30e-6, 10e-6, 20e-6}, 4e-6);
    sim.evaluate(0.0);
    const Vec3 f0 = force_on(sim, 0), f1 = force_on(sim, 1);
    EXPECT_GT(norm(f0), 0.0) << model;
    EXPECT_LT(norm(f0 + f1), 1e-12 * norm(f0)) << model;
  }
  EXPECT_EQ(make_radiation_pressure("nonsense", air(), kOmega, 0.0), nullptr);
}

TEST(RadiationPressureEffect, CutoffLeavesOutDistantPairs) {
  auto force_on_0 = [](double cutoff) {
    PhysicsSet ps = bare_physics(kF, kU0);
    ps.effects.push_back(make_radiation_pressure("viscous", air(), kOmega, cutoff));
    Particles p;
    p.push_back({0, 0, 0}, {}, 2e-6, kRho, 0);
    p.push_back({30e-6, 0, 0}, {}, 2e-6, kRho, 1);
    p.push_back({-90e-6, 0, 0}, {}, 2e-6, kRho, 2);
    Simulation sim(p, Box::open(), std::move(ps), IntegratorKind::exponential, 1e-6);
    sim.evaluate(0.0);
    return p.mass(0) * sim.rates().ax[0];
  };
  const ViscousRadiation v = viscous();
  const cd d = v.strength(2e-6, slip(2e-6));
  const double near = v.force({-30e-6, 0, 0}, d, d).x, far = v.force({90e-6, 0, 0}, d, d).x;
  EXPECT_NEAR(force_on_0(50e-6), near, 1e-12 * std::abs(near));
  EXPECT_NEAR(force_on_0(0.0), near + far, 1e-12 * std::abs(near));
}

TEST(ViscousRadiationKernel, RowKernelMatchesTheExactFormPairByPair) {
  // The volume kernel (closed form, inline exp and sincos, series in k_a r) against the exact
  // scalar form, one pair per row so that each pair is checked on its own, from r = delta/4 to 12 delta.
  const ViscousRadiation v = viscous();
  const double delta = v.medium.delta;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0), radius(0.3e-6, 5e-6);
  Particles p;
  p.push_back({0, 0, 0}, {}, 2e-6, kRho, 0);
  std::vector<cd> d{v.strength(2e-6, slip(2e-6))};
  const int n = 400;
  for (int k = 1; k <= n; ++k) {
    Vec3 x{u(rng), u(rng), u(rng)};
    x = (delta * (0.25 + 11.75 * (k - 1.0) / (n - 1)) / norm(x)) * x;
    const double r = radius(rng);
    p.push_back(x, {}, r, kRho, k);
    d.push_back(v.strength(r, slip(r)));
  }
  std::vector<double> dre, dim;
  for (const cd& z : d) { dre.push_back(z.real()); dim.push_back(z.imag()); }
  NeighbourList row;  // one row: partners 1 .. n at zero shift
  for (int k = 0; k < n; ++k) row.add(static_cast<std::uint32_t>(1 + k), 0, 0, 0);
  row.close_row();
  row.finish();
  const ViscousRowData data{row.packed(), p.x.data(), p.y.data(), p.z.data(),
                            dre.data(), dim.data(), 1.0, delta, viscous_kernel_near_m(delta), v.medium.k_acoustic,
                            3.0 / (8.0 * kPi * kOmega * kOmega * air().density)};
  double worst = 0.0;
  for (int k = 0; k < n; ++k) {
    const ViscousRowResult res = viscous_radiation_row(data, 0, k, k + 1);
    const Vec3 exact = v.force(p.position(0) - p.position(k + 1), d[0], d[k + 1]);
    if (res.near == 1) continue;  // left to the exact form: only the very first pair, at delta/4
    ASSERT_EQ(res.evaluated, 1u) << k;
    worst = std::max(worst, norm(Vec3{res.f[0], res.f[1], res.f[2]} - exact) / norm(exact));
  }
  EXPECT_LT(worst, 1e-11);
  // A whole row: the same sum as pair by pair, pairs below delta/4 counted as near.
  const ViscousRowResult all = viscous_radiation_row(data, 0, 0, n);
  EXPECT_EQ(all.evaluated + all.near, static_cast<std::uint64_t>(n));
}
