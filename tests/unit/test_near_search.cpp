// The two searches of the renewed rows (src/core/near_search.hpp): through cells and through
// every particle, which must give the same particles at the same images in the same order (the
// rows, and so the sums, do not depend on which one ran).
#include <gtest/gtest.h>

#include <random>

#include "core/near_search.hpp"

using namespace sonodem;

namespace {
// n particles in a periodic box of edge L [m], unwrapped as between builds: some lie up to two
// box edges outside it, and some on the faces of the cells.
Particles sample(std::size_t n, double L, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, L);
  std::uniform_int_distribution<int> shift(-2, 2);
  Particles p;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 x{u(rng), u(rng), u(rng)};
    if (i % 7 == 0) x = x + Vec3{shift(rng) * L, shift(rng) * L, shift(rng) * L};
    if (i % 11 == 0) x.y = L / 4.0 * static_cast<double>(i % 5);  // on cell faces of 4 cells per edge
    p.push_back(x, {}, 1e-6, 2000, static_cast<std::int64_t>(i));
  }
  return p;
}
}  // namespace

TEST(NearSearch, CellsFindWhatTheSearchOfEveryParticleFinds) {
  const double L = 1e-3;
  const Particles p = sample(3000, L, 5);
  std::vector<std::uint32_t> cell_of, order;
  std::size_t found = 0;
  for (const double search_r : {0.04e-3, 0.12e-3, 0.24e-3, 0.32e-3}) {  // 14 down to 3 cells per edge
    NearGrid grid;
    ASSERT_TRUE(grid.bin(p, L, 0, search_r, cell_of, order)) << search_r;
    std::vector<Near> by_cells, by_all;
    for (std::uint32_t m = 0; m < p.size(); m += 13) {
      grid.find(p, m, search_r, by_cells);
      find_near_all(p, m, L, 0, search_r, by_all);
      ASSERT_EQ(by_cells.size(), by_all.size()) << "m = " << m << ", search_r = " << search_r;
      for (std::size_t k = 0; k < by_all.size(); ++k) {
        EXPECT_EQ(by_cells[k].j, by_all[k].j);
        EXPECT_EQ(by_cells[k].a, by_all[k].a);
        EXPECT_EQ(by_cells[k].b, by_all[k].b);
        EXPECT_EQ(by_cells[k].c, by_all[k].c);
        EXPECT_EQ(by_cells[k].r2, by_all[k].r2);  // the same arithmetic, bit for bit
      }
      found += by_all.size();
    }
  }
  EXPECT_GT(found, 10000u);
}

TEST(NearSearch, CellsDeclineWhereTheyCannotHoldEveryImage) {
  const double L = 1e-3;
  const Particles p = sample(3000, L, 6);
  std::vector<std::uint32_t> cell_of, order;
  NearGrid grid;
  EXPECT_FALSE(grid.bin(p, L, 0, 0.34e-3, cell_of, order));  // fewer than 3 cells per edge
  EXPECT_FALSE(grid.bin(p, L, 1, 0.1e-3, cell_of, order));   // several images
  EXPECT_FALSE(grid.bin(p, 0.0, 0, 0.1e-3, cell_of, order)); // open box
  EXPECT_TRUE(grid.bin(p, L, 0, 0.1e-3, cell_of, order));
}
