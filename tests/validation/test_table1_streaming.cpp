// Table 1 with the streaming wake (docs/model.md 5.2, docs/streaming.md): the aligned pairs meet
// in tens of milliseconds (model.md: 13-52 ms); the pairs off the axis (the table's smallest angle
// is 8 degrees; model.md: only pairs within 2-5 degrees of the axis reach contact) are carried
// round the eddy and do not meet.
#include <gtest/gtest.h>

#include "cases/pair_sweep.hpp"
#include "io/config.hpp"

using namespace sonodem;

TEST(Table1Streaming, AlignedPairsMeetAndOffAxisPairsDoNot) {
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
    } else {
      EXPECT_FALSE(results[k].agglomerated) << "row " << k + 1 << " (theta0 = " << theta << " deg)";
    }
  }
  EXPECT_EQ(aligned, 4);
}
