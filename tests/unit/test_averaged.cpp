// The period-averaged integrator (docs/averaged.md): lone-particle periodic states, the drift of
// a lone particle, and, for volumes, thread-count independence and resume.
#include <gtest/gtest.h>

#include <omp.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cases/pair.hpp"
#include "cases/volume.hpp"
#include "cases/volume_run.hpp"
#include "core/averaged_integrator.hpp"
#include "core/averaged_phase.hpp"
#include "core/path_history.hpp"
#include "core/verlet_list.hpp"
#include "run_helpers.hpp"
#include "helpers.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"

using namespace sonodem;
using namespace sonodem::test;

namespace {
const std::string kPairs = SONODEM_SOURCE_DIR "/examples/gonzalez2003/pairs.toml";
const std::string kFlyash = SONODEM_SOURCE_DIR "/examples/flyash/145dB_333_a720.toml";

PhysicsSet with_gravity(PhysicsSet ps) {
  ps.body = {true, true, 9.81};
  ps.effects.push_back(std::make_unique<BodyForces>(ps.body, ps.gas));
  return ps;
}
}  // namespace

TEST(PeriodicState, StokesIsTheAnalyticLoneParticle) {
  const PhysicsSet ps = with_gravity(bare_physics(1000.0, 0.44, DragLaw::stokes));
  PeriodicStates states(ps);
  const PeriodicState& s = states.get(4e-6, 2400.0);
  const double tau = relaxation_time(4e-6, 2400.0, ps.gas);
  for (double t : {0.0, 1.3e-4, 5.1e-4, 9.9e-4}) {
    double vx, vz;
    s.velocity(t, vx, vz);
    EXPECT_NEAR(vx, ps.field.lone_particle_velocity(t, tau), 1e-12);
    EXPECT_NEAR(vz, -settling_speed(4e-6, 2400.0, ps.gas, 9.81), 1e-15);
  }
  double xx, xz;
  s.displacement(1e-3, xx, xz);  // one whole period: back where it started
  EXPECT_NEAR(xx, 0.0, 1e-15);
}

TEST(PeriodicState, OseenStateIsPeriodicUnderTheResolvedScheme) {
  // A lone particle started on the computed Oseen state stays on it under the resolved scheme at
  // a fine step (docs/model.md 4): the state is the nonlinear periodic solution, not the Stokes one.
  const PhysicsSet ps = with_gravity(bare_physics(700.0, 0.44, DragLaw::oseen));
  PeriodicStates states(ps);
  const PeriodicState& s = states.get(4e-6, 2400.0);
  double vx0, vz0;
  s.velocity(0.0, vx0, vz0);
  Simulation sim = one_particle(with_gravity(bare_physics(700.0, 0.44, DragLaw::oseen)), 4e-6, 2400.0, {vx0, 0.0, vz0},
                                IntegratorKind::exponential, 4000);
  const double period = 1.0 / 700.0;
  sim.run_until(3.25 * period);
  double vx, vz;
  s.velocity(0.25 * period, vx, vz);
  EXPECT_NEAR(sim.particles().vx[0], vx, 2e-4 * 0.44);
  // The Stokes state differs by far more than that at this phase.
  const double stokes = ps.field.lone_particle_velocity(0.25 * period, relaxation_time(4e-6, 2400.0, ps.gas));
  EXPECT_GT(std::abs(stokes - vx), 5 * 2e-4 * 0.44);
  double xx, xz;
  s.displacement(period, xx, xz);
  EXPECT_NEAR(xx, 0.0, 1e-12);
  EXPECT_NEAR(xz, 0.0, 1e-12);
}

TEST(PeriodicState, ExcursionBoundsHoldForEveryPairOfSizes) {
  // The neighbour-list margin of the averaged scheme: for every pair of sizes the relative
  // oscillation stays within the summed excursions about the gas path and about half of it, and
  // the second bound is the much smaller one for the largest particles (145 dB fly ash, Oseen).
  const PhysicsSet ps = with_gravity(bare_physics(1400.0, 1.218, DragLaw::oseen));
  PeriodicStates states(ps);
  std::vector<const PeriodicState*> s;
  for (double r : {0.3e-6, 0.8e-6, 1.5e-6, 2.5e-6, 4e-6, 6e-6}) s.push_back(&states.get(r, 2236.66));
  const double period = 1.0 / 1400.0;
  for (std::size_t i = 0; i < s.size(); ++i)
    for (std::size_t j = 0; j < s.size(); ++j)
      for (int k = 0; k < 1000; ++k) {  // off the 256 points the bounds were sampled at
        const double t = period * (k + 0.37) / 1000.0;
        double xi, zi, xj, zj;
        s[i]->displacement(t, xi, zi);
        s[j]->displacement(t, xj, zj);
        const double rel = std::hypot(xi - xj, zi - zj);
        EXPECT_LE(rel, (s[i]->excursion + s[j]->excursion) * (1.0 + 1e-3));
        EXPECT_LE(rel, (s[i]->half_gas_excursion + s[j]->half_gas_excursion) * (1.0 + 1e-3));
      }
  // Every size within about the gas displacement amplitude A of half the gas path (the Stokes
  // circle), while the largest particles swing by up to 2A about the gas path itself.
  const double gas_amplitude = 1.218 / (2.0 * kPi * 1400.0);  // U0/omega [m]
  for (const PeriodicState* x : s) EXPECT_LT(x->half_gas_excursion, 1.05 * gas_amplitude);
  EXPECT_GT(s[5]->excursion, 1.9 * gas_amplitude);
  EXPECT_LT(s[4]->half_gas_excursion + s[5]->half_gas_excursion, 0.55 * (s[4]->excursion + s[5]->excursion));
}

TEST(Averaged, LoneParticleDriftsWithTheSettlingOfItsState) {
  CaseDef def = load_case(kPairs, {"integrator.scheme=averaged", "pair.separation=0.01", "wake.enabled=false",
                                   "drag.law=stokes", "run.t_end=0.02"});
  Simulation sim = make_pair_simulation(def);
  const double z0 = sim.particles().z[0];
  sim.run_until(0.02);
  EXPECT_NEAR(sim.time(), 0.02, 1e-12);
  const double v_settle = settling_speed(4e-6, 2400.0, sim.physics().gas, 9.81);
  EXPECT_NEAR(sim.particles().z[0] - z0, -v_settle * 0.02, 1e-6 * v_settle * 0.02);
  EXPECT_NEAR(sim.particles().x[0], 0.0, 1e-15);
  // Far apart and without a wake, nothing limits the step but max_periods.
  EXPECT_EQ(static_cast<const AveragedIntegrator&>(sim.integrator()).next_periods(), def.integrator.max_periods);
}

TEST(Averaged, PairMeetsAtTheResolvedTimeAndStepsWholePeriods) {
  const auto resolved = run_pair(load_case(kPairs, {}));
  const auto averaged = run_pair(load_case(kPairs, {"integrator.scheme=averaged"}));
  ASSERT_TRUE(averaged.agglomerated);
  EXPECT_NEAR(averaged.t_agg_s, resolved.t_agg_s, 0.05 * resolved.t_agg_s);
  EXPECT_LT(averaged.steps * 100, resolved.steps);  // ticks are periods here, steps of dt there
}

namespace {
// At 138 dB the relative oscillation (the neighbour-list margin) is small: a quick test.
CaseDef dense_averaged(double t_end) {
  return load_case(kFlyash, {"volume.count=200", "volume.concentration=1e14", "wake.cutoff_factor=150",
                             "acoustic.spl=138", "integrator.scheme=averaged", "run.t_end=" + std::to_string(t_end)});
}

struct ThreadedRun {
  std::uint64_t hash;
  std::int64_t merges;
  std::size_t particles, members, candidates;  // at the end: particles, close-pair members, contact candidates
  std::int64_t renewals;                       // rows renewed instead of rebuilt (verlet_repair.cpp)
};
// The volume of `def` run to its end on `threads` threads (then back to the suite's 2).
ThreadedRun run_on(const CaseDef& def, int threads) {
  omp_set_num_threads(threads);
  Simulation sim = make_volume_simulation(def);
  sim.run_until(def.t_end());
  omp_set_num_threads(2);
  const auto* avg = dynamic_cast<const AveragedIntegrator*>(&sim.integrator());
  return {state_hash(sim), sim.counters().merges, sim.particles().size(),
          avg ? avg->close_pairs().members().size() : 0,
          sim.contact_candidates() ? sim.contact_candidates()->size() : 0,
          dynamic_cast<const VerletCellStrategy&>(sim.neighbour_strategy()).renewals()};
}
}  // namespace

TEST(Averaged, VolumeStateIndependentOfThreadCount) {
  for (const char* predictor : {"straight", "history"}) {
    CaseDef def = dense_averaged(0.003);
    def.integrator.predictor = predictor;
    const ThreadedRun one = run_on(def, 1), two = run_on(def, 2);
    EXPECT_GT(one.merges, 0) << predictor;
    EXPECT_GT(one.renewals, 0) << predictor;  // renewed rows are covered too
    EXPECT_EQ(one.merges, two.merges) << predictor;
    EXPECT_EQ(one.renewals, two.renewals) << predictor;
    EXPECT_EQ(one.hash, two.hash) << predictor;
  }
}

TEST(Averaged, VolumeResumeEqualsUninterrupted) {
  // With the history predictor the kept path travels in the checkpoint (AVG-02): a resume that
  // lost it would predict the next step on the straight drift and differ in the last digits.
  for (const char* predictor : {"straight", "history"}) {
    CaseDef def = dense_averaged(0.004);
    def.integrator.predictor = predictor;
    const auto full = test::expect_resume_equals_uninterrupted(def, 2, 4, std::string("sonodem_test_resume_averaged_") + predictor);
    std::filesystem::remove_all(full.parent_path());
  }
}

TEST(Averaged, HistoryPredictorChangesTheResultAndKeepsItsMerges) {
  // The history predictor is a different first evaluation, not a relabelled straight one: the
  // state differs; merges (whose particles start without a history) happen in both.
  std::uint64_t hash[2];
  std::int64_t merges[2];
  int k = 0;
  for (const char* predictor : {"straight", "history"}) {
    CaseDef def = dense_averaged(0.003);
    def.integrator.predictor = predictor;
    Simulation sim = make_volume_simulation(def);
    sim.run_until(def.t_end());
    hash[k] = state_hash(sim);
    merges[k++] = sim.counters().merges;
  }
  EXPECT_NE(hash[0], hash[1]);
  EXPECT_GT(merges[1], 0);
}

TEST(PathHistory, FollowsItsParticlesThroughMergesAndReordering) {
  // Four particles with ids 10..13 keep paths of width 2; then 11 is absorbed, 12 merges (keeps
  // its id, grows), and the rest are reordered: the paths follow by id, the grown one is unmatched.
  Particles p;
  for (int k = 0; k < 4; ++k) p.push_back({}, {}, 1e-6 * (k + 1), 1000.0, 10 + k);
  std::vector<float> paths = {0, 0.5f, 1, 1.5f, 2, 2.5f, 3, 3.5f};
  PathHistory h;
  h.keep(p, paths, 2);
  EXPECT_TRUE(paths.empty());
  Particles q;
  q.push_back({}, {}, 1e-6 * 4, 1000.0, 13);
  q.push_back({}, {}, 3.5e-6, 1000.0, 12);
  q.push_back({}, {}, 1e-6 * 1, 1000.0, 10);
  std::vector<char> matched;
  ASSERT_FALSE(h.take(q, 3, paths, matched));  // another width: no history
  ASSERT_TRUE(h.take(q, 2, paths, matched));
  ASSERT_EQ(paths.size(), 6u);
  EXPECT_EQ(matched, (std::vector<char>{1, 0, 1}));
  EXPECT_EQ(paths[0], 3.0f); EXPECT_EQ(paths[1], 3.5f);
  EXPECT_EQ(paths[4], 0.0f); EXPECT_EQ(paths[5], 0.5f);
  EXPECT_FALSE(h.ready());  // taken once
  EXPECT_FALSE(h.take(q, 2, paths, matched));
}

TEST(Averaged, ListHoldsEveryPairThatItsOscillationCanBringWithinReach) {
  // The list invariant behind the per-pair margins (docs/averaged.md 2), checked after every step
  // of a merging volume: a pair missing from the list is farther than r_c (a wake pair) or
  // R_i + R_j (a contact candidate) by more than its own margin min(e_i + e_j, h_i + h_j), taken
  // from the particles' current sizes, so merged particles count with their new oscillation.
  // (Halving the pair margins in the builder makes it fail at 41 pairs; leaving out the charge of
  // margin growth to the skin does not, here: the skin's slack absorbs it in this volume.)
  const CaseDef def = load_case(kFlyash, {"volume.count=200", "volume.concentration=1e13", "wake.cutoff_factor=100",
                                          "acoustic.spl=150", "integrator.scheme=averaged", "run.t_end=1"});
  Simulation sim = make_volume_simulation(def);
  const auto& verlet = dynamic_cast<const VerletCellStrategy&>(sim.neighbour_strategy());
  auto& avg = dynamic_cast<AveragedIntegrator&>(sim.integrator());
  const double rc = verlet.params().cutoff_m;
  ASSERT_LT(rc, 0.5 * sim.box().edge);  // one image per pair: the minimum image is the pair
  std::int64_t checked_after_merges = 0;
  for (int step = 0; step < 40; ++step) {
    const auto merges = sim.counters().merges;
    sim.step();
    sim.update_neighbours();  // as the next step begins
    const Particles& p = sim.particles();
    const std::size_t n = p.size();
    std::vector<char> listed(n * n, 0), candidate(n * n, 0);
    for (std::size_t i = 0; i < n; ++i)
      sim.neighbour_list().for_each_partner(i, [&](std::uint32_t j, const Vec3&) { listed[i * n + j] = 1; });
    for (const ContactPair& c : *sim.contact_candidates()) candidate[c.i * n + c.j] = 1;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j) {
        const PeriodicState& a = avg.states().get(p.radius[i], p.density[i]);
        const PeriodicState& b = avg.states().get(p.radius[j], p.density[j]);
        const double margin = std::min(a.excursion + b.excursion, a.half_gas_excursion + b.half_gas_excursion);
        const double d = norm(sim.box().minimum_image(p.position(i) - p.position(j)));
        if (!listed[i * n + j] || !listed[j * n + i]) {
          EXPECT_GT(d - margin, rc) << "step " << step << " pair " << i << ", " << j;
        }
        if (!candidate[i * n + j]) {
          EXPECT_GT(d - margin, p.radius[i] + p.radius[j]) << "step " << step;
        }
      }
    if (sim.counters().merges > merges) ++checked_after_merges;
  }
  EXPECT_GT(checked_after_merges, 3);  // the merges whose margin growth the test is about
}

TEST(PeriodicState, SizeClassesShareTheStateOfTheirCentre) {
  // integrator.state_class_width (issue 8): radii within one class share one cached state, that of
  // the class centre, which is within half the width in ln R of each radius, so that the settling
  // speed (~R^2) and the amplitude differ from the radius's own by at most about the width.
  const PhysicsSet ps = with_gravity(bare_physics(1400.0, 1.218, DragLaw::oseen));
  const double width = 1e-4;
  PeriodicStates classes(ps, 12, width), exact(ps);
  const double centre = std::exp(std::round(std::log(1.3e-6) / width) * width);
  const PeriodicState& a = classes.get(centre * (1.0 + 0.3 * width), 2236.66);
  const PeriodicState& b = classes.get(centre * (1.0 - 0.3 * width), 2236.66);
  EXPECT_EQ(&a, &b);
  EXPECT_EQ(classes.size(), 1u);
  EXPECT_NE(&classes.get(centre * (1.0 + 0.7 * width), 2236.66), &a);
  for (double r : {0.4e-6, 1.3e-6, 4.1e-6}) {
    const PeriodicState& c = classes.get(r, 2236.66);
    const PeriodicState& e = exact.get(r, 2236.66);
    EXPECT_LE(std::abs(std::log(classes.class_radius(r) / r)), 0.5 * width * (1.0 + 1e-9));
    EXPECT_LE(std::abs(c.mean_z() / e.mean_z() - 1.0), 1.05 * width) << r;
    EXPECT_LE(std::abs(std::hypot(c.cx[1], c.cx[2]) / std::hypot(e.cx[1], e.cx[2]) - 1.0), 1.05 * width) << r;
    EXPECT_GT(std::abs(c.mean_z() / e.mean_z() - 1.0), 0.0) << r;  // a class state, not the exact one
  }
}

TEST(PeriodicState, DisplacementIsTheIntegralOfTheVelocityLessItsMean) {
  // displacement_at sums the integrated series with 1/h from a table and one division by omega
  // (the contact search samples it for every candidate pair): against Simpson's rule over the
  // velocity series of an Oseen state with 12 harmonics, at several times of the period.
  const PhysicsSet ps = with_gravity(bare_physics(1400.0, 1.218, DragLaw::oseen));
  PeriodicStates states(ps);
  const PeriodicState& s = states.get(2.4e-6, 2236.66);
  ASSERT_EQ(s.harmonics(), 12);
  const double period = 1.0 / 1400.0;
  for (const double f : {0.1, 0.37, 0.5, 0.83, 1.0}) {
    const double t = f * period;
    const int m = 4000;  // Simpson intervals (even)
    double ix = 0.0, iz = 0.0;
    for (int k = 0; k <= m; ++k) {
      double vx, vz;
      s.velocity(t * k / m, vx, vz);
      const double w = (k == 0 || k == m) ? 1.0 : (k % 2 == 1 ? 4.0 : 2.0);
      ix += w * (vx - s.mean_x());
      iz += w * (vz - s.mean_z());
    }
    ix *= t / (3.0 * m);
    iz *= t / (3.0 * m);
    double xx, xz;
    s.displacement(t, xx, xz);
    // The lab x displacement adds the imposed first harmonic: only v_int is integrated here.
    const double x = s.omega * t;
    const double imposed = (s.lab_shift_a1 * std::sin(x) + s.lab_shift_b1 * (1.0 - std::cos(x))) / s.omega;
    const double scale = s.excursion + std::abs(imposed);
    EXPECT_NEAR(xx - imposed, ix, 1e-12 * scale) << "f = " << f;
    EXPECT_NEAR(xz, iz, 1e-12 * scale) << "f = " << f;
  }
}

TEST(PeriodicState, RelativeSwingBoundsTheRelativeOscillation) {
  // The bound of |xi_a - xi_b| used by the contact search and the step limit (docs/averaged.md 3):
  // above the sampled maximum, far below the sum of the excursions for similar sizes, zero for one size.
  const PhysicsSet ps = with_gravity(bare_physics(1400.0, 1.218, DragLaw::oseen));
  PeriodicStates states(ps);
  const PeriodicState& a = states.get(0.8e-6, 2236.66);
  const PeriodicState& b = states.get(1.0e-6, 2236.66);
  const PeriodicState& c = states.get(1.65e-6, 2236.66);
  EXPECT_NEAR(relative_swing(a, a), 0.0, 1e-18);
  for (const PeriodicState* other : {&b, &c}) {
    double sampled = 0.0;
    for (int k = 0; k <= 512; ++k) {
      const double t = k / 512.0 / 1400.0;
      double xa, za, xb, zb;
      a.displacement(t, xa, za);
      other->displacement(t, xb, zb);
      sampled = std::max(sampled, std::hypot(xa - xb, za - zb));
    }
    const double bound = relative_swing(a, *other);
    EXPECT_GE(bound, sampled);
    EXPECT_LT(bound, 1.5 * sampled);
    EXPECT_LT(bound, a.excursion + other->excursion);
  }
}

TEST(PeriodicState, RelativeSpeedBoundsTheRelativeVelocity) {
  // The contact search skips the samples that a pair cannot cross to touching at this bound of
  // |d/dt (xi_a - xi_b)| (docs/averaged.md 4): above the largest finite-difference speed, and
  // not far above it.
  const PhysicsSet ps = with_gravity(bare_physics(1400.0, 1.218, DragLaw::oseen));
  PeriodicStates states(ps);
  const PeriodicState& a = states.get(0.8e-6, 2236.66);
  EXPECT_NEAR(relative_speed_bound(a, a), 0.0, 1e-18);
  for (const double radius : {1.0e-6, 1.65e-6, 6.0e-6}) {
    const PeriodicState& other = states.get(radius, 2236.66);
    const int samples = 4096;
    const double dt = 1.0 / 1400.0 / samples;  // [s]
    double fastest = 0.0, px = 0.0, pz = 0.0;
    for (int k = 0; k <= samples; ++k) {
      double xa, za, xb, zb;
      a.displacement(k * dt, xa, za);
      other.displacement(k * dt, xb, zb);
      if (k > 0) fastest = std::max(fastest, std::hypot(xa - xb - px, za - zb - pz) / dt);
      px = xa - xb; pz = za - zb;
    }
    const double bound = relative_speed_bound(a, other);
    EXPECT_GE(bound, fastest) << radius;
    EXPECT_LT(bound, 1.5 * fastest) << radius;
  }
}

TEST(Averaged, LargeVolumeIndependentOfThreadCount) {
  // 1200 particles at 142 dB: enough that the source terms, the close-pair selection and its
  // members (about 290), the placing at the phase points and the contact search (about 580
  // candidates) are shared among the threads, not only the rows.
  const std::string case_142 = SONODEM_SOURCE_DIR "/examples/flyash/142dB_2664_a432.toml";
  const std::vector<std::vector<std::string>> variants = {
      {"wake.tangential=oseen", "integrator.span_max_periods=16", "integrator.span_tolerance=0.3"},
      {"wake.tangential=paper", "radiation_pressure.enabled=true"}};
  for (const auto& extra : variants) {
    std::vector<std::string> sets{"volume.count=1200", "integrator.scheme=averaged", "integrator.predictor=history",
                                  "integrator.corrections=1", "run.t_end=0.006"};
    sets.insert(sets.end(), extra.begin(), extra.end());
    const CaseDef def = load_case(case_142, sets);
    const ThreadedRun one = run_on(def, 1), two = run_on(def, 2);
    EXPECT_EQ(one.hash, two.hash) << extra[0];
    // The shared loops were reached: sources and close-pair selection from 1024 particles
    // (effect.hpp, close_pairs.hpp), members and contact candidates from kParallelThreshold.
    EXPECT_GE(one.particles, 1024u) << extra[0];
    EXPECT_GE(one.members, averaged::kParallelThreshold) << extra[0];
    EXPECT_GE(one.candidates, averaged::kParallelThreshold) << extra[0];
  }
}
