// The paper's Eq. 25 statistics, checked on the paper's own DEM column of Table 1.
#include <gtest/gtest.h>

#include <charconv>

#include "cases/stats.hpp"
#include "io/csv.hpp"

using namespace sonodem;

TEST(Stats, PapersDemColumnAgainstExperiment) {
  const CsvTable t = read_csv(SONODEM_SOURCE_DIR "/examples/gonzalez2003/table1.csv");
  const int e = t.column("t_exp_ms"), d = t.column("t_dem_ms");
  std::vector<double> dev;
  for (const auto& row : t.rows) {
    const double te = std::stod(row[e]), td = std::stod(row[d]);
    dev.push_back((te - td) / te);
  }
  const DeviationStats s = deviation_stats(dev);
  EXPECT_EQ(s.count, 20u);
  EXPECT_NEAR(s.mean, 0.091, 0.0005);
  EXPECT_NEAR(s.sd, 0.347, 0.0005);
  EXPECT_NEAR(s.mean_abs, 0.285, 0.0005);
}

TEST(Stats, PopulationStandardDeviation) {
  const DeviationStats s = deviation_stats({1.0, -1.0, 1.0, -1.0});
  EXPECT_DOUBLE_EQ(s.mean, 0.0);
  EXPECT_DOUBLE_EQ(s.sd, 1.0);  // population, not sample (which would be 1.1547)
  EXPECT_DOUBLE_EQ(s.mean_abs, 1.0);
}
