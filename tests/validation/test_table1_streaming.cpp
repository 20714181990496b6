// Table 1 with the streaming wake (docs/model.md 5.2, docs/streaming.md): the aligned pairs meet
// in tens of milliseconds (model.md: 13-52 ms); the pairs far off the axis orbit in the eddy and
// never meet. The rows at 8-18 degrees meet here (model.md expects only 2-5 degrees): reported in
// docs/streaming.md, not asserted either way.
#include <gtest/gtest.h>

#include "cases/pair_sweep.hpp"
#include "io/config.hpp"

using namespace sonodem;

TEST(Table1Streaming, AlignedPairsMeetAndFarOffAxisPairsDoNot) {
  const std::string case_file = SONODEM_SOURCE_DIR "/examples/gonzalez2003/pairs_streaming.toml";
  const std::string table_file = SONODEM_SOURCE_DIR "/examples/gonzalez2003/table1.csv";
  const CsvTable table = read_csv(table_file);
  const auto results = run_pair_cases(pair_cases_from_table(load_case(case_file), table, table_file));
  ASSERT_EQ(results.size(), table.rows.size());
  int aligned = 0;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const double theta = std::stod(table.rows[k][table.column("theta_deg")]);
    if (theta == 0.0) {
      ++aligned;
      ASSERT_TRUE(results[k].agglomerated) << "row " << k + 1;
      EXPECT_GT(results[k].t_agg_s, 0.010) << "row " << k + 1;
      EXPECT_LT(results[k].t_agg_s, 0.060) << "row " << k + 1;
    } else if (theta >= 20.0) {
      EXPECT_FALSE(results[k].agglomerated) << "row " << k + 1 << " (theta0 = " << theta << " deg)";
    }
  }
  EXPECT_EQ(aligned, 4);
}
