// Per-particle effect spans of the averaged integrator (core/effect_spans.hpp, docs/averaged.md 3):
// without slack they are the plain scheme bit for bit; with it they save evaluations and stay
// close to the plain scheme; they are independent of the thread count and survive a resume.
// Also the near-pair correction (integrator.corrector_reach, core/averaged_near.cpp), which saves
// evaluations in the same volumes.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "cases/pair.hpp"
#include "cases/volume.hpp"
#include "core/averaged_integrator.hpp"
#include "io/checkpoint.hpp"
#include "io/config.hpp"
#include "run_helpers.hpp"

using namespace sonodem;
using namespace sonodem::test;

namespace {
const std::string kPairs = SONODEM_SOURCE_DIR "/examples/gonzalez2003/pairs.toml";
const std::string kFlyash = SONODEM_SOURCE_DIR "/examples/flyash/145dB_333_a720.toml";

// A dense 138 dB volume (small oscillation margins: quick), history predictor, 2 corrections.
CaseDef volume(double t_end, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets{"volume.count=200", "volume.concentration=1e14", "wake.cutoff_factor=150",
                                "acoustic.spl=138", "integrator.scheme=averaged", "integrator.predictor=history",
                                "integrator.corrections=2", "run.t_end=" + std::to_string(t_end)};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_case(kFlyash, sets);
}

struct Outcome {
  std::uint64_t hash;
  std::int64_t merges;
  std::uint64_t evaluations;
  std::map<std::int64_t, std::pair<Vec3, double>> at;  // id -> (position [m], radius [m])
  std::map<std::int64_t, Vec3> start;
};

Outcome run(const CaseDef& def) {
  Simulation sim = make_volume_simulation(def);
  Outcome o;
  const Particles& p = sim.particles();
  for (std::size_t i = 0; i < p.size(); ++i) o.start[p.id[i]] = p.position(i);
  sim.run_until(def.t_end());
  o.hash = state_hash(sim);
  o.merges = sim.counters().merges;
  o.evaluations = sim.counters().pair_evaluations;
  for (std::size_t i = 0; i < p.size(); ++i) o.at[p.id[i]] = {p.position(i), p.radius[i]};
  return o;
}
}  // namespace

TEST(EffectSpans, WithoutSlackTheyAreThePlainSchemeBitForBit) {
  // A tolerance far below any change of the effects gives spans of one period: every particle is
  // evaluated at every step, from a copy of the full list.
  const Outcome plain = run(volume(0.003));
  const Outcome spans = run(volume(0.003, {"integrator.span_max_periods=16", "integrator.span_tolerance=1e-30", "integrator.span_abs_tolerance=0"}));
  EXPECT_GT(plain.merges, 0);
  EXPECT_EQ(spans.merges, plain.merges);
  EXPECT_EQ(spans.evaluations, plain.evaluations);
  EXPECT_EQ(spans.hash, plain.hash);
}

namespace {
// The 145 dB volume in the oseen convention, which merges rarely (a merge sends every row that
// reads the merged particle back to one-period spans), to 0.03 s (42 periods).
CaseDef oseen_volume(const std::vector<std::string>& extra) {
  std::vector<std::string> sets{"wake.tangential=oseen", "wake.cutoff_factor=300", "integrator.scheme=averaged",
                                "integrator.predictor=history", "integrator.corrections=2", "run.t_end=0.03"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return load_case(kFlyash, sets);
}

// The rms position difference of the particles that merged in neither run, relative to their rms
// drift from the mean (the box is far larger than any displacement here: no image is needed).
double relative_rms(const Outcome& plain, const Outcome& spans) {
  double err2 = 0.0, drift2 = 0.0;
  Vec3 mean{};
  std::size_t n = 0;
  for (const auto& [id, a] : plain.at) mean = mean + (a.first - plain.start.at(id));
  mean = (1.0 / static_cast<double>(plain.at.size())) * mean;
  for (const auto& [id, a] : plain.at) {
    const auto b = spans.at.find(id);
    if (b == spans.at.end() || b->second.second != a.second) continue;
    const Vec3 e = b->second.first - a.first, d = a.first - plain.start.at(id) - mean;
    err2 += dot(e, e);
    drift2 += dot(d, d);
    ++n;
  }
  EXPECT_GT(n, 300u);
  return std::sqrt(err2 / drift2);
}

void expect_close(const Outcome& plain, const Outcome& spans) { EXPECT_LT(relative_rms(plain, spans), 0.02); }
}  // namespace

TEST(EffectSpans, SaveEvaluationsAndStayCloseToThePlainScheme) {
  const Outcome plain = run(oseen_volume({}));
  for (const char* coast : {"true", "false"}) {
    SCOPED_TRACE(std::string("span_coast = ") + coast);
    const Outcome spans = run(oseen_volume({"integrator.span_max_periods=16", "integrator.span_tolerance=0.1",
                                            std::string("integrator.span_coast=") + coast}));
    EXPECT_LT(spans.evaluations * 10, plain.evaluations * 7) << spans.evaluations << " of " << plain.evaluations;
    expect_close(plain, spans);
  }
}

TEST(EffectSpans, CoastingIsNotIntegrating) {
  // Coasting replaces the integration of the inactive particles: another result, not the same one.
  auto def = [](const char* coast) {
    return oseen_volume({"integrator.span_max_periods=16", "integrator.span_tolerance=0.1", "run.t_end=0.01",
                         std::string("integrator.span_coast=") + coast});
  };
  EXPECT_NE(run(def("true")).hash, run(def("false")).hash);
}


TEST(EffectSpans, IndependentOfThreadCountAndResumable) {
  // The dense volume merges at nearly every step; the oseen one keeps long spans and coasts, and
  // with the straight predictor it keeps them without coasting.
  const CaseDef defs[] = {
      volume(0.004, {"integrator.span_max_periods=16", "integrator.span_tolerance=0.03"}),
      oseen_volume({"integrator.span_max_periods=16", "integrator.span_tolerance=0.1", "run.t_end=0.012"}),
      oseen_volume({"integrator.span_max_periods=16", "integrator.span_tolerance=0.1", "run.t_end=0.012",
                    "integrator.predictor=straight"})};
  int k_def = 0;
  for (const CaseDef& def : defs) {
    SCOPED_TRACE(k_def);
    std::uint64_t hash[2];
    for (int k = 0; k < 2; ++k) {
      omp_set_num_threads(k + 1);
      hash[k] = run(def).hash;
    }
    omp_set_num_threads(1);
    EXPECT_EQ(hash[0], hash[1]);
    // The spans, kept effects and motion travel in the checkpoint (AVG-03): a resume that lost
    // them would evaluate every particle at its first step and differ.
    const std::int64_t first = k_def == 0 ? 2 : 5, second = k_def == 0 ? 4 : 10;  // steps (periods)
    const auto full =
        expect_resume_equals_uninterrupted(def, first, second, "sonodem_test_resume_spans_" + std::to_string(k_def++));
    std::filesystem::remove_all(full.parent_path());
  }
}

TEST(EffectSpans, PairMeetsAtTheTimeOfThePlainScheme) {
  // Straight predictor: spans with integration; history predictor: they coast as well (steps of
  // one period at the start and near contact), bounded by the miss of the extrapolated chord.
  for (const char* predictor : {"straight", "history"}) {
    SCOPED_TRACE(predictor);
    const std::string pred = std::string("integrator.predictor=") + predictor;
    const auto plain = run_pair(load_case(kPairs, {"integrator.scheme=averaged", pred}));
    const auto spans = run_pair(load_case(kPairs, {"integrator.scheme=averaged", pred, "integrator.span_max_periods=16",
                                                   "integrator.span_tolerance=0.03"}));
    ASSERT_TRUE(plain.agglomerated);
    ASSERT_TRUE(spans.agglomerated);
    EXPECT_NEAR(spans.t_agg_s, plain.t_agg_s, 0.01 * plain.t_agg_s);
  }
}

TEST(EffectSpans, CoastingPairIsBoundedByTheMissOfItsChord) {
  // Table 1's 5 kHz, 143 um, 14 degree row, where a coasting particle's chord changes fastest:
  // 0.1 % from the plain scheme, 3.9 % when the chord's miss does not bound the span.
  const std::vector<std::string> row{"integrator.scheme=averaged", "integrator.predictor=history",
                                     "acoustic.frequency=5000", "pair.separation=143e-6", "pair.angle=14"};
  std::vector<std::string> with = row;
  with.insert(with.end(), {"integrator.span_max_periods=16", "integrator.span_tolerance=0.03"});
  const auto plain = run_pair(load_case(kPairs, row));
  const auto spans = run_pair(load_case(kPairs, with));
  ASSERT_TRUE(plain.agglomerated);
  ASSERT_TRUE(spans.agglomerated);
  EXPECT_NEAR(spans.t_agg_s, plain.t_agg_s, 0.015 * plain.t_agg_s);
}

TEST(EffectSpans, BadSettingsAreRefusedByName) {
  const std::string zero = error_of([] { volume(0.01, {"integrator.span_tolerance=0"}); });
  EXPECT_NE(zero.find("integrator.span_tolerance"), std::string::npos) << zero;
  const std::string none = error_of([] { volume(0.01, {"integrator.span_max_periods=0"}); });
  EXPECT_NE(none.find("integrator.span_max_periods"), std::string::npos) << none;
}

TEST(NeighbourList, CopyRowsKeepsOnlyTheChosenRows) {
  NeighbourList all;
  all.build_all_pairs(4);
  NeighbourList some;
  some.copy_rows(all, {1, 0, 0, 1});
  ASSERT_EQ(some.particles(), 4u);
  EXPECT_EQ(some.end(0) - some.begin(0), 3u);
  EXPECT_EQ(some.end(1), some.begin(1));
  EXPECT_EQ(some.end(2), some.begin(2));
  for (std::uint32_t k = some.begin(3), m = all.begin(3); k < some.end(3); ++k, ++m)
    EXPECT_EQ(some.partner(k), all.partner(m));
  EXPECT_EQ(some.entries(), 6u);
}

TEST(NeighbourList, CopyRowsHoldsExactlyWhatItKeeps) {
  // The copy is made at every step with spans; it must not keep the capacity of a larger copy
  // before it (the largest array of such a run) nor grow by doubling.
  NeighbourList all;
  all.build_all_pairs(200);
  NeighbourList some;
  some.copy_rows(all, std::vector<char>(200, 1));
  std::vector<char> few(200, 0);
  few[7] = few[150] = 1;
  some.copy_rows(all, few);
  ASSERT_EQ(some.entries(), 2u * 199u);
  const std::size_t words = some.entries() + NeighbourList::kPadding, starts = 201;
  EXPECT_EQ(some.bytes(), (words + starts) * sizeof(std::uint32_t));
}

TEST(NeighbourList, CopyWithinKeepsExactlyThePairsWithinReachOfTheKeptRows) {
  Simulation sim = make_volume_simulation(volume(0.001));
  sim.update_neighbours();
  const NeighbourList& all = sim.neighbour_list();
  const Particles& p = sim.particles();
  const double edge = sim.box().edge;
  // The largest pair distance of the list: the reach is a fraction of it.
  double far = 0.0;
  auto distance = [&](std::size_t i, std::uint32_t k) {
    const auto im = all.image(k);
    const std::uint32_t j = all.partner(k);
    const Vec3 d = p.position(i) - (p.position(j) + Vec3{im[0] * edge, im[1] * edge, im[2] * edge});
    return std::sqrt(dot(d, d));
  };
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = all.begin(i); k < all.end(i); ++k) far = std::max(far, distance(i, k));
  NeighbourList near, near_some;
  near.copy_within(all, p, 0.4 * far);
  std::vector<char> some(p.size(), 0);  // the rows of the active particles only (effect spans)
  for (std::size_t i = 1; i < p.size(); i += 2) some[i] = 1;
  near_some.copy_within(all, p, 0.4 * far, &some);
  ASSERT_EQ(near.particles(), all.particles());
  ASSERT_EQ(near_some.particles(), all.particles());
  std::size_t kept = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::uint32_t m = near.begin(i);
    if (some[i]) {
      ASSERT_EQ(near_some.end(i) - near_some.begin(i), near.end(i) - near.begin(i)) << "row " << i;
      for (std::uint32_t k = near.begin(i), s = near_some.begin(i); k < near.end(i); ++k, ++s)
        EXPECT_EQ(near_some.partner(s), near.partner(k));
    } else {
      EXPECT_EQ(near_some.end(i), near_some.begin(i)) << "row " << i;
    }
    for (std::uint32_t k = all.begin(i); k < all.end(i); ++k) {
      if (distance(i, k) >= 0.4 * far) continue;
      ASSERT_LT(m, near.end(i)) << "row " << i;
      EXPECT_EQ(near.partner(m), all.partner(k));
      EXPECT_EQ(near.image(m), all.image(k));
      ++m;
      ++kept;
    }
    EXPECT_EQ(m, near.end(i)) << "row " << i;
  }
  EXPECT_GT(kept, 0u);
  EXPECT_LT(kept, all.entries());
}

TEST(CorrectorReach, NearPairsAloneCorrectedStayCloseAndSaveEvaluations) {
  // The far pairs' part held from the first evaluation moves the positions by far less than the
  // drift; without it (a missing far part) the error would be of the order of the drift itself.
  const Outcome full = run(oseen_volume({}));
  const Outcome near = run(oseen_volume({"integrator.corrector_reach=0.3"}));
  EXPECT_LT(near.evaluations * 10, full.evaluations * 7) << near.evaluations << " of " << full.evaluations;
  EXPECT_LT(relative_rms(full, near), 0.02);
  // With every pair of the list near (a reach beyond the key's range, set here directly), the far
  // part is exactly zero and the corrector passes evaluate exactly the full rows: the same motion
  // bit for bit (only the count of evaluations differs, by the first pass's near evaluation).
  CaseDef all_near = oseen_volume({"run.t_end=0.01"});
  all_near.integrator.corrector_reach = 3.0;
  const Outcome same = run(all_near), reference = run(oseen_volume({"run.t_end=0.01"}));
  EXPECT_GT(same.evaluations, reference.evaluations);
  EXPECT_TRUE(same.at == reference.at);
  EXPECT_NE(near.hash, full.hash);
}

TEST(CorrectorReach, IndependentOfThreadCountWithSpans) {
  const CaseDef def = oseen_volume({"integrator.corrector_reach=0.3", "integrator.span_max_periods=16",
                                    "integrator.span_tolerance=0.3", "volume.count=600", "run.t_end=0.003"});
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const Outcome one = run(def);
  omp_set_num_threads(2);
  const Outcome two = run(def);
  omp_set_num_threads(threads);
  EXPECT_EQ(one.hash, two.hash);
}

TEST(CorrectorReach, BadSettingsAreRefusedByName) {
  for (const char* bad : {"integrator.corrector_reach=1", "integrator.corrector_reach=-0.1"}) {
    const std::string e = error_of([&] { volume(0.01, {bad}); });
    EXPECT_NE(e.find("integrator.corrector_reach"), std::string::npos) << e;
  }
  // A pair case has no cutoff to take the fraction of: refused, not ignored.
  const std::string pair = error_of(
      [] { run_pair(load_case(kPairs, {"integrator.scheme=averaged", "integrator.corrector_reach=0.3"})); });
  EXPECT_NE(pair.find("integrator.corrector_reach = 0.3"), std::string::npos) << pair;
}
