// Table 1 of the paper (examples/gonzalez2003/table1.csv): the specification's own times t_spec_ms
// must be reproduced within 5 % with the defaults (paper tangential convention), t_spec_mpre_ms
// with the viscous radiation pressure on, and the conventions must behave as docs/model.md 5 and
// 12 say.
#include <gtest/gtest.h>

#include "cases/pair_sweep.hpp"
#include "io/config.hpp"

using namespace sonodem;

namespace {
const std::string kCase = SONODEM_SOURCE_DIR "/examples/gonzalez2003/pairs.toml";
const std::string kTable = SONODEM_SOURCE_DIR "/examples/gonzalez2003/table1.csv";

std::vector<double> column(const CsvTable& t, const char* name) {
  std::vector<double> v;
  for (const auto& row : t.rows) v.push_back(std::stod(row[t.column(name)]));
  return v;
}
std::vector<PairResult> run_all(const std::vector<std::string>& sets) {
  const CsvTable table = read_csv(kTable);
  return run_pair_cases(pair_cases_from_table(load_case(kCase, sets), table, kTable));
}
}  // namespace

TEST(Table1, PaperConventionWithinFivePercentOfSpecification) {
  const CsvTable table = read_csv(kTable);
  const auto spec = column(table, "t_spec_ms");
  const auto results = run_all({});
  ASSERT_EQ(results.size(), 20u);
  for (std::size_t k = 0; k < results.size(); ++k) {
    ASSERT_TRUE(results[k].agglomerated) << "row " << k + 1;
    EXPECT_NEAR(results[k].t_agg_s * 1e3, spec[k], 0.05 * spec[k]) << "row " << k + 1;
  }
}

TEST(Table1, ViscousRadiationPressureWithinFivePercentOfSpecification) {
  const CsvTable table = read_csv(kTable);
  const auto spec = column(table, "t_spec_mpre_ms"), without = column(table, "t_spec_ms");
  const auto results = run_all({"radiation_pressure.enabled=true"});
  ASSERT_EQ(results.size(), 20u);
  for (std::size_t k = 0; k < results.size(); ++k) {
    ASSERT_TRUE(results[k].agglomerated) << "row " << k + 1;
    EXPECT_NEAR(results[k].t_agg_s * 1e3, spec[k], 0.05 * spec[k]) << "row " << k + 1;
    EXPECT_GT(results[k].t_agg_s * 1e3, 1.4 * without[k]) << "row " << k + 1 << ": the force delays every pair";
  }
}

TEST(Table1, InviscidRadiationPressureHardlyMatters) {
  // docs/model.md 6.2: about 1e5 times weaker than 6.1: the times stay within 1 % of those without it
  // (it matters only in the last micrometres before contact, where 1/r^4 is largest).
  const auto without = run_all({});
  const auto inviscid = run_all({"radiation_pressure.enabled=true", "radiation_pressure.model=inviscid"});
  for (std::size_t k = 0; k < without.size(); ++k) {
    ASSERT_TRUE(inviscid[k].agglomerated) << "row " << k + 1;
    EXPECT_NEAR(inviscid[k].t_agg_s, without[k].t_agg_s, 0.01 * without[k].t_agg_s) << "row " << k + 1;
  }
}

TEST(Table1, OseenConventionOnlyAlignedPairsMeet) {
  const CsvTable table = read_csv(kTable);
  const auto theta = column(table, "theta_deg");
  const auto paper = run_all({});
  const auto oseen = run_all({"wake.tangential=oseen"});
  for (std::size_t k = 0; k < oseen.size(); ++k) {
    if (theta[k] == 0.0) {
      // On the axis the tangential part vanishes: both conventions give the same time.
      ASSERT_TRUE(oseen[k].agglomerated) << "row " << k + 1;
      EXPECT_DOUBLE_EQ(oseen[k].t_agg_s, paper[k].t_agg_s) << "row " << k + 1;
    } else {
      EXPECT_FALSE(oseen[k].agglomerated) << "row " << k + 1 << ": pairs at an angle rotate side by side";
    }
  }
}

TEST(Table1, PrescribedEntrainmentBracketsThePaperAtLowFrequency) {
  // docs/model.md 12: at low frequency dynamic entrainment is faster than the paper's DEM, and
  // prescribed entrainment with the table's q_p is on the other side.
  const CsvTable table = read_csv(kTable);
  const auto f = column(table, "f_hz"), paper = column(table, "t_dem_ms");
  const auto dynamic = run_all({});
  const auto prescribed = run_all({"entrainment.mode=prescribed", "entrainment.qp=0.5"});
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (f[k] > 800.0) continue;
    ASSERT_TRUE(prescribed[k].agglomerated) << "row " << k + 1;
    EXPECT_LT(dynamic[k].t_agg_s * 1e3, paper[k]) << "row " << k + 1;
    EXPECT_GT(prescribed[k].t_agg_s * 1e3, paper[k]) << "row " << k + 1;
  }
}

namespace {
std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// The period-averaged integrator (with the settings `averaged`) against the resolved exponential
// scheme (n = 250), both tangential conventions and with the viscous radiation pressure: every row
// where the pair meets within 5 %, the mean within 3 %, and the same rows meet (docs/averaged.md 5).
void expect_within_five_percent_of_resolved(const std::vector<std::string>& averaged_sets) {
  for (const char* convention : {"wake.tangential=paper", "wake.tangential=oseen", "radiation_pressure.enabled=true"}) {
    const auto resolved = run_all({convention});
    const auto averaged = run_all(joined({convention}, averaged_sets));
    double sum = 0.0;
    int met = 0;
    for (std::size_t k = 0; k < resolved.size(); ++k) {
      ASSERT_EQ(averaged[k].agglomerated, resolved[k].agglomerated) << convention << " row " << k + 1;
      if (!resolved[k].agglomerated) continue;
      const double dev = (averaged[k].t_agg_s - resolved[k].t_agg_s) / resolved[k].t_agg_s;
      EXPECT_LT(std::abs(dev), 0.05) << convention << " row " << k + 1;
      sum += dev;
      ++met;
    }
    ASSERT_GT(met, 0);
    EXPECT_LT(std::abs(sum / met), 0.03) << convention;
  }
}

// With the radiation pressure the wake attraction and the radiation repulsion nearly cancel on the
// axis, so the agglomeration time is sensitive to any drift error: there the resolved scheme at
// n = 250 is itself up to 5 % early. The averaged scheme's predictor-corrector converges to the
// resolved scheme's fine-step limit (n = 4000): every row within 2 %, the mean within 1 %
// (docs/averaged.md 5).
void expect_radiation_pressure_at_the_fine_resolved_step(const std::vector<std::string>& averaged_sets) {
  const auto resolved = run_all({"radiation_pressure.enabled=true", "integrator.steps_per_period=4000"});
  const auto averaged = run_all(joined({"radiation_pressure.enabled=true"}, averaged_sets));
  double sum = 0.0;
  for (std::size_t k = 0; k < resolved.size(); ++k) {
    ASSERT_TRUE(resolved[k].agglomerated && averaged[k].agglomerated) << "row " << k + 1;
    const double dev = (averaged[k].t_agg_s - resolved[k].t_agg_s) / resolved[k].t_agg_s;
    EXPECT_LT(std::abs(dev), 0.02) << "row " << k + 1;
    sum += dev;
  }
  EXPECT_LT(std::abs(sum / static_cast<double>(resolved.size())), 0.01);
}

// The history predictor (docs/averaged.md 2) starts each step from the previous period's path:
// one corrector pass (2 Q evaluations per step instead of 4 Q) is to meet the same targets.
const std::vector<std::string> kHistoryOneCorrection = {"integrator.scheme=averaged", "integrator.predictor=history",
                                                        "integrator.corrections=1"};
}  // namespace

TEST(Table1, AveragedSchemeWithinFivePercentOfResolved) {
  expect_within_five_percent_of_resolved({"integrator.scheme=averaged"});
}

TEST(Table1, AveragedSchemeWithRadiationPressureMatchesTheFineResolvedStep) {
  expect_radiation_pressure_at_the_fine_resolved_step({"integrator.scheme=averaged"});
}

TEST(Table1, HistoryPredictorWithOneCorrectionWithinFivePercentOfResolved) {
  expect_within_five_percent_of_resolved(kHistoryOneCorrection);
}

TEST(Table1, HistoryPredictorWithRadiationPressureMatchesTheFineResolvedStep) {
  expect_radiation_pressure_at_the_fine_resolved_step(kHistoryOneCorrection);
}
