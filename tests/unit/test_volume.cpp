// 3D periodic volumes (docs/model.md sections 5, 8 and 10): neighbour lists against brute force,
// periodic images, merging in 3D, thread-count independence and resume.
#include <gtest/gtest.h>

#include "physics/radiation_pressure.hpp"

#include <omp.h>

#include <algorithm>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <tuple>

#include "cases/volume.hpp"
#include "cases/volume_run.hpp"
#include "core/verlet_list.hpp"
#include "helpers.hpp"
#include "run_helpers.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"

using namespace sonodem;
using namespace sonodem::test;

namespace {
const std::string kFlyash = SONODEM_SOURCE_DIR "/examples/flyash/145dB_333_a720.toml";

using Entry = std::tuple<std::uint32_t, long, long, long>;  // j and the shift in box edges
std::vector<std::vector<Entry>> rows_of(const NeighbourList& nl, double edge) {
  std::vector<std::vector<Entry>> rows(nl.particles());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    nl.for_each_partner(i, [&](std::uint32_t j, const Vec3& s) {
      rows[i].emplace_back(j, std::lround(s.x / edge), std::lround(s.y / edge), std::lround(s.z / edge));
    });
    std::sort(rows[i].begin(), rows[i].end());
  }
  return rows;
}

Particles random_particles(std::size_t n, double edge, std::uint64_t seed, double radius = 1e-6) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, edge), v(-0.1, 0.1);
  Particles p;
  for (std::size_t i = 0; i < n; ++i) p.push_back({u(rng), u(rng), u(rng)}, {v(rng), v(rng), v(rng)}, radius, 2000, i);
  return p;
}
}  // namespace

class VerletAgainstBruteForce : public ::testing::TestWithParam<double> {};

TEST_P(VerletAgainstBruteForce, SamePartnersAndImages) {
  // cutoff / L from well below to well above 1/2 (several images of each particle).
  const double edge = 1e-3, cutoff = GetParam() * edge, skin = 0.05 * edge;
  Particles p = random_particles(300, edge, 11);
  VerletCellStrategy strategy({cutoff, skin});
  NeighbourList verlet, brute;
  strategy.build(p, Box::cube(edge), verlet);  // sorts the particles
  brute.build_brute_force(p, Box::cube(edge), cutoff + skin);
  EXPECT_EQ(rows_of(verlet, edge), rows_of(brute, edge));
  EXPECT_GT(brute.entries(), 0u);
}

TEST_P(VerletAgainstBruteForce, PairMarginsKeepEveryPairWithinItsOwnReach) {
  // The averaged integrator's lists (issue 8): with per-particle oscillation bounds e, h a pair is
  // listed when within r_c + skin + min(e_i + e_j, h_i + h_j), its own margin, not the largest.
  const double edge = 1e-3, cutoff = GetParam() * edge, skin = 0.05 * edge;
  Particles p = random_particles(300, edge, 12);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> size(0.5e-6, 3e-6);
  for (double& r : p.radius) r = size(rng);
  // e grows faster with size than h, so that either sum can be the smaller one.
  auto bounds = [](double r, double) { return std::pair{40e-6 * (r / 1e-6) * (r / 1e-6), 30e-6 * (r / 1e-6)}; };
  double top_e[2] = {0, 0}, top_h[2] = {0, 0};
  for (double r : p.radius) {
    const auto [e, h] = bounds(r, 0.0);
    if (e > top_e[0]) { top_e[1] = top_e[0]; top_e[0] = e; } else { top_e[1] = std::max(top_e[1], e); }
    if (h > top_h[0]) { top_h[1] = top_h[0]; top_h[0] = h; } else { top_h[1] = std::max(top_h[1], h); }
  }
  const double margin = std::min(top_e[0] + top_e[1], top_h[0] + top_h[1]);
  VerletCellStrategy strategy({cutoff, skin});
  strategy.set_motion_margin(margin);
  strategy.set_oscillation_bounds(bounds);
  NeighbourList verlet, brute;
  strategy.build(p, Box::cube(edge), verlet);  // sorts the particles
  brute.build_brute_force(p, Box::cube(edge), cutoff + skin + margin);
  std::vector<std::vector<Entry>> expected(p.size());
  std::size_t dropped = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    brute.for_each_partner(i, [&](std::uint32_t j, const Vec3& s) {
      const auto [ei, hi] = bounds(p.radius[i], 0.0);
      const auto [ej, hj] = bounds(p.radius[j], 0.0);
      if (norm(p.position(i) - p.position(j) - s) <= cutoff + skin + std::min(ei + ej, hi + hj))
        expected[i].emplace_back(j, std::lround(s.x / edge), std::lround(s.y / edge), std::lround(s.z / edge));
      else
        ++dropped;
    });
    std::sort(expected[i].begin(), expected[i].end());
  }
  EXPECT_EQ(rows_of(verlet, edge), expected);
  EXPECT_GT(dropped, brute.entries() / 10);  // the pair margins matter in this sample
  EXPECT_LT(verlet.entries(), brute.entries());
}

INSTANTIATE_TEST_SUITE_P(CutoffOverEdge, VerletAgainstBruteForce, ::testing::Values(0.2, 0.45, 0.6, 1.3));

namespace {
// One evaluation of a single effect on 300 random particles, through the Verlet cell strategy or a
// brute-force list; per particle id either the gas velocity (flow effects) or the acceleration.
struct ByIdResult {
  std::vector<std::pair<std::int64_t, Vec3>> by_id;
  std::uint64_t pairs = 0;
};
ByIdResult evaluate_by_id(const Particles& p, double edge, double cutoff, bool verlet, bool forces,
                          const std::function<std::unique_ptr<Effect>(const PhysicsSet&)>& make_effect) {
  PhysicsSet ps = bare_physics(1400.0, 1.2, DragLaw::oseen);
  ps.effects.push_back(make_effect(ps));
  std::unique_ptr<NeighbourStrategy> strategy;
  if (verlet) strategy = std::make_unique<VerletCellStrategy>(VerletParams{cutoff, 0.05e-3});
  Simulation sim(p, Box::cube(edge), std::move(ps), IntegratorKind::exponential, 1e-6, std::move(strategy));
  if (!verlet) sim.mutable_neighbour_list().build_brute_force(p, Box::cube(edge), cutoff);
  sim.evaluate(0.0);
  const Rates& r = sim.rates();
  ByIdResult out;
  for (std::size_t i = 0; i < sim.particles().size(); ++i)
    out.by_id.push_back({sim.particles().id[i], forces ? Vec3{r.ax[i], r.ay[i], r.az[i]} : Vec3{r.ux[i], r.uy[i], r.uz[i]}});
  std::sort(out.by_id.begin(), out.by_id.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  out.pairs = sim.counters().pair_evaluations;
  return out;
}

void expect_verlet_equals_brute_force(std::uint64_t seed, bool forces, double tolerance,
                                      const std::function<std::unique_ptr<Effect>(const PhysicsSet&)>& make_effect) {
  const double edge = 1e-3, cutoff = 0.6e-3;
  const Particles p = random_particles(300, edge, seed);
  const auto fast = evaluate_by_id(p, edge, cutoff, true, forces, make_effect);
  const auto slow = evaluate_by_id(p, edge, cutoff, false, forces, make_effect);
  EXPECT_EQ(fast.pairs, slow.pairs);
  for (std::size_t k = 0; k < fast.by_id.size(); ++k)
    EXPECT_NEAR(norm(fast.by_id[k].second - slow.by_id[k].second), 0.0, tolerance * norm(slow.by_id[k].second))
        << "id " << fast.by_id[k].first;
}
}  // namespace

TEST(Volume, WakeSumsWithVerletListEqualBruteForce) {
  expect_verlet_equals_brute_force(5, false, 1e-12, [](const PhysicsSet&) -> std::unique_ptr<Effect> {
    return std::make_unique<Wake>(WakeParams{TangentialConvention::paper, 0.6e-3});
  });
}

namespace {
// Minimum-image separation of particle ids 0 and 1 after `steps`, and the step of contact.
std::pair<Vec3, std::int64_t> periodic_pair(const Vec3& x0, const Vec3& d) {
  const double edge = 1e-3;
  PhysicsSet ps = bare_physics(1400.0, 1.218, DragLaw::oseen);
  ps.effects.push_back(std::make_unique<Wake>(WakeParams{TangentialConvention::paper, 0.3e-3}));
  Particles p;
  const Box box = Box::cube(edge);
  p.push_back(box.wrap(x0), {0.1, 0, 0}, 2.0e-6, 2236.66, 0);
  p.push_back(box.wrap(x0 + d), {0.1, 0, 0}, 0.7e-6, 2236.66, 1);
  Simulation sim(std::move(p), box, std::move(ps), IntegratorKind::exponential, 1.0 / (1400.0 * 250),
                 std::make_unique<VerletCellStrategy>(VerletParams{0.3e-3, 0.03e-3}));
  Vec3 sep;
  while (sim.counters().merges == 0 && sim.counters().steps < 3000) {
    sim.step();
    if (sim.particles().size() == 2) {
      const auto a = sim.particles().id[0] == 0 ? 0u : 1u;
      sep = box.minimum_image(sim.particles().position(1 - a) - sim.particles().position(a));
    }
  }
  return {sep, sim.counters().merges ? sim.counters().steps : -1};
}
}  // namespace

TEST(Volume, PairAcrossTheBoundaryBehavesLikeThePairInTheMiddle) {
  const Vec3 d{-30e-6, 5e-6, 3e-6};  // the small particle 30 um upstream of the large one
  const auto middle = periodic_pair({0.5e-3, 0.5e-3, 0.5e-3}, d);
  const auto across = periodic_pair({0.01e-3, 0.999e-3, 0.5e-3}, d);  // straddles x = 0 and y = L
  EXPECT_GT(middle.second, 0);  // they meet
  EXPECT_EQ(middle.second, across.second);
  EXPECT_NEAR(norm(middle.first - across.first), 0.0, 1e-9 * norm(d));
}

TEST(Volume, MergingManyClustersConservesVolumeAndMomentum) {
  // A dense periodic box: chains of overlaps across the boundary, merged until none is left.
  const double edge = 50e-6;
  Particles p = random_particles(400, edge, 9, 1.5e-6);
  const Box box = Box::cube(edge);
  double volume = 0.0;
  Vec3 momentum;
  for (std::size_t i = 0; i < p.size(); ++i) { volume += p.volume(i); momentum += p.mass(i) * p.velocity(i); }
  std::size_t merges = 0;
  for (auto pairs = find_overlaps(p, box); !pairs.empty(); pairs = find_overlaps(p, box))
    merges += merge_clusters(p, box, pairs).size();
  double volume_after = 0.0;
  Vec3 momentum_after;
  for (std::size_t i = 0; i < p.size(); ++i) { volume_after += p.volume(i); momentum_after += p.mass(i) * p.velocity(i); }
  EXPECT_GT(merges, 20u);
  EXPECT_LT(p.size(), 380u);
  EXPECT_NEAR(volume_after, volume, 1e-13 * volume);
  EXPECT_NEAR(norm(momentum_after - momentum), 0.0, 1e-13 * norm(momentum));
  std::vector<std::int64_t> ids = p.id;
  std::sort(ids.begin(), ids.end());
  EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end());  // ids stay unique
}

namespace {
// A dense, quickly merging fly-ash volume (paper convention, 300 times N0).
CaseDef dense_case(std::int64_t steps) {
  return load_case(kFlyash, {"volume.count=400", "volume.concentration=1e14", "wake.cutoff_factor=150",
                             "run.t_end=" + std::to_string(steps / (1400.0 * 250))});
}
std::uint64_t hash_after(const CaseDef& def, int threads, std::int64_t* merges) {
  omp_set_num_threads(threads);
  Simulation sim = make_volume_simulation(def);
  sim.run_until(def.t_end());
  omp_set_num_threads(2);
  *merges = sim.counters().merges;
  return state_hash(sim);
}
}  // namespace

TEST(Volume, StateHashIndependentOfThreadCount) {
  const CaseDef def = dense_case(600);
  std::int64_t m1 = 0, m2 = 0;
  const std::uint64_t one = hash_after(def, 1, &m1), two = hash_after(def, 2, &m2);
  EXPECT_GT(m1, 0);  // merges happen, so merging is covered too
  EXPECT_EQ(m1, m2);
  EXPECT_EQ(one, two);
}

TEST(Volume, RadiationPressureThreadIndependentAndWithinTheCutoff) {
  // docs/model.md 6.1 in 3D: unlike particles, the row kernel with its exact near-field fallback.
  CaseDef def = dense_case(100);
  apply_override(def, "radiation_pressure.enabled=true");
  std::int64_t m1 = 0, m2 = 0;
  const std::uint64_t one = hash_after(def, 1, &m1), two = hash_after(def, 2, &m2);
  EXPECT_EQ(m1, m2);
  EXPECT_EQ(one, two);
  CaseDef without = dense_case(100);
  std::int64_t m0 = 0;
  EXPECT_NE(hash_after(without, 1, &m0), one);  // the force acts
}

TEST(Volume, RadiationPressureSumsWithVerletListEqualBruteForce) {
  expect_verlet_equals_brute_force(9, true, 1e-10, [](const PhysicsSet& ps) {
    return make_radiation_pressure("viscous", ps.gas, ps.field.omega(), 0.6e-3);
  });
}

TEST(Volume, ResumeEqualsUninterrupted) {
  const auto full = test::expect_resume_equals_uninterrupted(dense_case(800), 333, 601, "sonodem_test_resume");
  EXPECT_NE(test::file_text(full / "timeseries.csv").find(",400,1,"), std::string::npos);  // the t = 0 row
  std::filesystem::remove_all(full.parent_path());
}

TEST(Volume, GeometryFromCountAndConcentration) {
  const CaseDef def = load_case(kFlyash);
  const VolumeGeometry g = volume_geometry(def);
  EXPECT_NEAR(g.edge_m, 1.0e-3, 1e-6);
  EXPECT_NEAR(g.cutoff_m, 720 * 0.8e-6, 1e-12);
  const CaseDef big = load_case(kFlyash, {"volume.count=2664"});
  EXPECT_NEAR(volume_geometry(big).edge_m, 2.0e-3, 2e-6);
}

TEST(Volume, LognormalRadiiAndSteadyStart) {
  const CaseDef def = load_case(kFlyash, {"volume.count=4000", "volume.concentration=1e12"});
  Simulation sim = make_volume_simulation(def);
  const Particles& p = sim.particles();
  double mean_log = 0.0, var_log = 0.0;
  for (double r : p.radius) mean_log += std::log(r);
  mean_log /= p.size();
  for (double r : p.radius) var_log += (std::log(r) - mean_log) * (std::log(r) - mean_log);
  var_log /= p.size();
  EXPECT_NEAR(std::exp(mean_log), 0.8e-6, 0.02 * 0.8e-6);
  EXPECT_NEAR(std::exp(std::sqrt(var_log)), 1.3, 0.02);
  // No overlaps, and each particle on its lone periodic state.
  EXPECT_TRUE(find_overlaps(p, sim.box()).empty());
  for (std::size_t i = 0; i < 20; ++i) {
    const double tau = relaxation_time(p.radius[i], p.density[i], sim.physics().gas);
    EXPECT_DOUBLE_EQ(p.vx[i], sim.physics().field.lone_particle_velocity(0.0, tau));
  }
}

TEST(Volume, BadVolumeInput) {
  auto error_of = [](const std::vector<std::string>& sets) {
    try {
      load_case(kFlyash, sets);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error_of({"entrainment.mode=prescribed", "entrainment.qp=0.5"}).find("pair cases only"), std::string::npos);
  EXPECT_NE(error_of({"wake.cutoff_factor=0"}).find("needs a cutoff"), std::string::npos);
  EXPECT_NE(error_of({"volume.count=0"}).find("volume.count = 0 is out of range"), std::string::npos);
  EXPECT_NE(error_of({"volume.sigma_g=0.5"}).find("volume.sigma_g = 0.5 is out of range: accepted [1, 10]"),
            std::string::npos);
}
