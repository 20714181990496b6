// Close pairs of the period-averaged integrator (docs/averaged.md 2, "Close pairs"): which pairs
// are close, and that their sub-points resolve a pair that 16 phase points alias.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>

#include "cases/pair.hpp"
#include "cases/volume.hpp"
#include "core/averaged_integrator.hpp"
#include "core/close_pairs.hpp"
#include "helpers.hpp"
#include "io/config.hpp"

using namespace sonodem;

namespace {
const std::string kUnequal = SONODEM_SOURCE_DIR "/examples/flyash/pair_145dB_unequal.toml";
const std::string kFlyash = SONODEM_SOURCE_DIR "/examples/flyash/145dB_333_a720.toml";

double t_agg(std::vector<std::string> sets) {
  const PairResult r = run_pair(load_case(kUnequal, sets));
  EXPECT_TRUE(r.agglomerated);
  return r.t_agg_s;
}
}  // namespace

TEST(ClosePairs, SelectsThePairsThatOscillatePastEachOtherCloseBy) {
  // 0 and 1 oscillate against each other with an amplitude of 100 um, 40 um apart; 2 and 3 move
  // alike (no relative oscillation), 10 um apart, 5 mm away; 4 moves as 1, 1 mm from 0.
  Particles p;
  p.push_back({0.0, 0.0, 0.0}, {}, 1e-6, 2000.0, 0);
  p.push_back({40e-6, 0.0, 0.0}, {}, 2e-6, 2000.0, 1);
  p.push_back({5e-3, 0.0, 0.0}, {}, 1e-6, 2000.0, 2);
  p.push_back({5.01e-3, 0.0, 0.0}, {}, 2e-6, 2000.0, 3);
  p.push_back({1e-3, 0.0, 0.0}, {}, 2e-6, 2000.0, 4);
  std::vector<double> amplitude(4 * p.size(), 0.0);
  amplitude[4 * 1] = amplitude[4 * 4] = 100e-6;  // [m]
  NeighbourList all;
  all.build_all_pairs(p.size());
  ClosePairs close;
  close.select(p, all, amplitude, 16, {3, 0.2});
  // 2 pi 100 um / 16 = 39 um per interval against max(40 - 200, 3) um: close. 0-4: against
  // 0.2 x (1000 - 200) um: not; 1-4 and 2-3: no relative oscillation; the others farther.
  ASSERT_EQ(close.pairs(), 2u);
  EXPECT_EQ(close.list().end(0) - close.list().begin(0), 1u);
  EXPECT_EQ(close.list().partner(close.list().begin(0)), 1u);
  EXPECT_EQ(close.list().partner(close.list().begin(1)), 0u);
  EXPECT_EQ(close.members(), (std::vector<std::uint32_t>{0, 1}));
  EXPECT_EQ(close.slot(1), 1);
  EXPECT_EQ(close.slot(2), -1);
  // A smaller fraction reaches farther: 39 um > 0.04 x 800 um (0-4), but not 0.04 x 3800 um.
  close.select(p, all, amplitude, 16, {3, 0.04});
  EXPECT_EQ(close.pairs(), 4u);
  EXPECT_EQ(close.members(), (std::vector<std::uint32_t>{0, 1, 4}));
  // K = 1 is the scheme without sub-points; at Q = 4096 the sweep (0.15 um) is below 0.2 of the
  // contact distance (3 um), the closest that the test assumes.
  close.select(p, all, amplitude, 16, {1, 0.2});
  EXPECT_FALSE(close.any());
  close.select(p, all, amplitude, 4096, {3, 0.2});
  EXPECT_FALSE(close.any());
}

TEST(ClosePairs, UnequalFlyAshPairMeetsAtTheResolvedTime) {
  // 0.8 and 2.0 um at 145 dB, 40 um apart: the relative oscillation (97 um) carries them past each
  // other every period. Measured: resolved 18.36 ms (n = 1000; 18.59 at n = 250), averaged 17.87 ms
  // (K = 3), 7.90 ms without sub-points.
  const double resolved = t_agg({"integrator.steps_per_period=1000"});
  const double averaged = t_agg({"integrator.scheme=averaged"});
  const double aliased = t_agg({"integrator.scheme=averaged", "integrator.close_pair_points=1"});
  EXPECT_NEAR(averaged, resolved, 0.05 * resolved);
  EXPECT_GT(std::abs(aliased - resolved), 0.3 * resolved);  // what the sub-points are for
  // A lone close pair at K sub-points of Q intervals is the scheme at K Q phase points.
  const double fine = t_agg({"integrator.scheme=averaged", "integrator.close_pair_points=4"});
  const double q64 = t_agg({"integrator.scheme=averaged", "integrator.phase_points=64", "integrator.close_pair_points=1"});
  EXPECT_NEAR(fine, q64, 1e-3 * q64);
  EXPECT_NEAR(fine, resolved, 0.01 * resolved);
  // The same for an odd K, whose middle sub-point is the phase point itself (stored once).
  const double q48 = t_agg({"integrator.scheme=averaged", "integrator.phase_points=48", "integrator.close_pair_points=1"});
  EXPECT_NEAR(averaged, q48, 1e-3 * q48);
}

TEST(ClosePairs, DenseVolumeHasCloseUnequalPairs) {
  // The volume of Averaged.VolumeStateIndependentOfThreadCount and VolumeResumeEqualsUninterrupted:
  // it has close pairs, so those tests cover their sub-points.
  CaseDef def = load_case(kFlyash, {"volume.count=200", "volume.concentration=1e14", "wake.cutoff_factor=150",
                                    "acoustic.spl=138", "integrator.scheme=averaged", "run.t_end=0.0015"});
  Simulation sim = make_volume_simulation(def);
  sim.run_until(def.t_end());
  const auto& close = static_cast<const AveragedIntegrator&>(sim.integrator()).close_pairs();
  EXPECT_TRUE(close.any());
  EXPECT_LT(close.pairs(), sim.neighbour_list().entries() / 4);
}

TEST(ClosePairs, TheSetDependsOnTheFractionTimesThePhasePoints) {
  // The docs/averaged.md 5 setting for quasi-steady volumes, Q = 8 with close_pair_sweep = 0.4,
  // rests on this: a pair is close when 2 pi A / Q > f d, so (Q, f) = (8, 0.4) selects exactly
  // the pairs of (16, 0.2), and (8, 0.2) more of them.
  Particles p;
  std::vector<double> amplitude;
  std::uint64_t state = 12345;
  auto uniform = [&] {  // a 64-bit linear congruential generator, in [0, 1)
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) * 0x1.0p-53;
  };
  for (std::uint32_t i = 0; i < 300; ++i) {
    p.push_back({1e-3 * uniform(), 1e-3 * uniform(), 1e-3 * uniform()}, {}, (0.5 + 2.5 * uniform()) * 1e-6, 2000.0, i);
    for (int c = 0; c < 4; ++c) amplitude.push_back(60e-6 * (uniform() - 0.5));  // [m]
  }
  NeighbourList all;
  all.build_all_pairs(p.size());
  auto pairs_of = [&](int q, double f) {
    ClosePairs close;
    close.select(p, all, amplitude, q, {3, f});
    std::vector<std::pair<std::uint32_t, std::uint32_t>> out;
    for (std::uint32_t i = 0; i < p.size(); ++i)
      for (std::uint32_t k = close.list().begin(i); k < close.list().end(i); ++k) out.emplace_back(i, close.list().partner(k));
    return out;
  };
  const auto q16 = pairs_of(16, 0.2), q8_same = pairs_of(8, 0.4), q8 = pairs_of(8, 0.2);
  EXPECT_GT(q16.size(), 20u);
  EXPECT_EQ(q8_same, q16);
  EXPECT_GT(q8.size(), 2 * q16.size());

  // holds(i, j), which exempts a close pair from the spans' contact cap, is the selected set.
  ClosePairs close;
  close.select(p, all, amplitude, 16, {3, 0.2});
  std::size_t held = 0;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = 0; j < p.size(); ++j) {
      const bool listed = std::find(q16.begin(), q16.end(), std::pair{i, j}) != q16.end();
      EXPECT_EQ(close.holds(i, j), listed) << i << " " << j;
      held += close.holds(i, j);
    }
  EXPECT_EQ(held, q16.size());
}
