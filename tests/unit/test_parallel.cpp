// The parts of the MPI layer that need no MPI (issue 11): brick grids, ownership, the rows a
// partitioned Verlet list builds, ensemble seeds and summaries.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "cases/ensemble.hpp"
#include "core/verlet_list.hpp"
#include "io/case_def.hpp"
#include "parallel/domain.hpp"

using namespace sonodem;

TEST(Domain, BrickDimsAreTheMostCubicFactorisation) {
  EXPECT_EQ(brick_dims(1), (std::array<int, 3>{1, 1, 1}));
  EXPECT_EQ(brick_dims(2), (std::array<int, 3>{2, 1, 1}));
  EXPECT_EQ(brick_dims(4), (std::array<int, 3>{2, 2, 1}));
  EXPECT_EQ(brick_dims(8), (std::array<int, 3>{2, 2, 2}));
  EXPECT_EQ(brick_dims(12), (std::array<int, 3>{3, 2, 2}));
  EXPECT_EQ(brick_dims(7), (std::array<int, 3>{7, 1, 1}));
  EXPECT_THROW(Domain(4, 1.0, {3, 1, 1}), std::invalid_argument);
}

TEST(Domain, EveryPositionHasOneOwnerAndBricksHoldEqualShares) {
  const Domain d(6, 2.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 2.0);
  std::vector<int> count(6, 0);
  for (int k = 0; k < 60000; ++k) ++count[d.rank_of({u(rng), u(rng), u(rng)})];
  for (int c : count) EXPECT_NEAR(c, 10000, 500);
  EXPECT_EQ(d.rank_of({0.0, 0.0, 0.0}), 0);
  EXPECT_EQ(d.rank_of({1.999999, 1.999999, 1.999999}), 5);
}

TEST(PartitionedVerlet, RanksTogetherBuildExactlyTheRowsOfOneProcess) {
  const double edge = 1e-3;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, edge);
  Particles p0;
  for (int i = 0; i < 400; ++i) p0.push_back({u(rng), u(rng), u(rng)}, {}, 5e-6, 2000, i);
  const VerletParams params{0.3 * edge, 0.05 * edge};
  Particles whole = p0;
  VerletCellStrategy one(params);
  NeighbourList all;
  one.build(whole, Box::cube(edge), all);
  const Domain d(3, edge);
  std::size_t rows_seen = 0, contacts_seen = 0;
  for (int r = 0; r < 3; ++r) {
    Particles part = p0;
    VerletCellStrategy s(params);
    s.set_partition(r, [&](const Vec3& x) { return d.rank_of(x); });
    NeighbourList mine;
    s.build(part, Box::cube(edge), mine);
    ASSERT_EQ(part.id, whole.id);  // the same order on every rank
    for (std::size_t i = 0; i < part.size(); ++i) {
      if (s.owners()[i] != r) {
        EXPECT_EQ(mine.begin(i), mine.end(i));
        continue;
      }
      ++rows_seen;
      ASSERT_EQ(mine.end(i) - mine.begin(i), all.end(i) - all.begin(i));
      for (std::uint32_t k = 0; k < mine.end(i) - mine.begin(i); ++k) {
        EXPECT_EQ(mine.partner(mine.begin(i) + k), all.partner(all.begin(i) + k));
        EXPECT_EQ(mine.image(mine.begin(i) + k), all.image(all.begin(i) + k));
      }
    }
    for (const ContactPair& c : s.contacts_list()) EXPECT_EQ(s.owners()[c.i], r);
    contacts_seen += s.contacts_list().size();
  }
  EXPECT_EQ(rows_seen, whole.size());
  EXPECT_EQ(contacts_seen, one.contacts_list().size());
}

TEST(Ensemble, SeedsAndSweeps) {
  EXPECT_EQ(parse_seeds("1-4,10"), (std::vector<std::uint64_t>{1, 2, 3, 4, 10}));
  EXPECT_THROW(parse_seeds("4-1"), ConfigError);
  EXPECT_THROW(parse_seeds("1,1"), ConfigError);
  EXPECT_THROW(parse_seeds("x"), ConfigError);
  const auto [key, values] = parse_sweep("acoustic.spl=140,145");
  EXPECT_EQ(key, "acoustic.spl");
  EXPECT_EQ(values, (std::vector<std::string>{"140", "145"}));
  EXPECT_THROW(parse_sweep("acoustic.spl"), ConfigError);
  const auto m = ensemble_members({1, 2}, key, values);
  ASSERT_EQ(m.size(), 4u);
  EXPECT_EQ(m[3].dir, std::filesystem::path("acoustic.spl_145/seed_0002"));
}

TEST(Ensemble, SummaryHasMeanAndSampleSpread) {
  const auto dir = std::filesystem::temp_directory_path() / "sonodem_ensemble_summary_test";
  std::filesystem::remove_all(dir);
  const auto members = ensemble_members({1, 2, 3}, "", {});
  const double last[] = {0.9, 0.8, 0.7};
  for (int k = 0; k < 3; ++k) {
    std::filesystem::create_directories(dir / members[k].dir);
    std::ofstream(dir / members[k].dir / "timeseries.csv")
        << "t,n,n_over_n0\n0,10,1\n0.5,9," << last[k] << "\n";
  }
  EXPECT_EQ(write_ensemble_summary(dir, members), 2u);
  std::ifstream in(dir / "summary.csv");
  std::string header, first, second;
  std::getline(in, header); std::getline(in, first); std::getline(in, second);
  EXPECT_EQ(first, ",0,3,1,0,1,1");
  EXPECT_EQ(second, ",0.5,3,0.8,0.1,0.7,0.9");
  std::filesystem::remove_all(dir);
}
