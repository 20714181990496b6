// The packed neighbour list (issue 8): one 32-bit word per entry, its images widened as needed,
// the shifts the very doubles (image L), and the Verlet lists equal to the brute-force ones for
// images far beyond one box edge (tiny boxes, large cutoffs).
#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "core/neighbours.hpp"
#include "core/verlet_list.hpp"

using namespace sonodem;

TEST(NeighbourList, EntriesAreOneWordAndKeepIndexAndImage) {
  const double edge = 1.7e-3;
  const std::uint32_t big = 5000000;  // needs 23 bits
  NeighbourList nl;
  nl.clear(edge);
  EXPECT_EQ(nl.image_bits(), 2);
  nl.add(5, -1, 0, 2);
  nl.add(big, 1, 1, -1);
  nl.close_row();
  nl.add(3, 0, 0, 0);
  nl.close_row();
  nl.finish();
  EXPECT_EQ(nl.partner(0), 5u);
  EXPECT_EQ(nl.image(0), (std::array<int, 3>{-1, 0, 2}));
  EXPECT_EQ(nl.shift(0).x, -1 * edge);  // exactly the product a builder computes
  EXPECT_EQ(nl.shift(0).z, 2 * edge);
  EXPECT_EQ(nl.image(1), (std::array<int, 3>{1, 1, -1}));
  // A farther image widens every entry to 3 bits per axis without changing any of them.
  nl.add(9, -3, 4, 0);
  EXPECT_EQ(nl.image_bits(), 3);
  EXPECT_EQ(nl.partner(1), big);
  EXPECT_EQ(nl.image(0), (std::array<int, 3>{-1, 0, 2}));
  EXPECT_EQ(nl.image(nl.entries() + NeighbourList::kPadding), (std::array<int, 3>{-3, 4, 0}));
  EXPECT_EQ(nl.shift(nl.entries() + NeighbourList::kPadding).y, 4 * edge);
}

TEST(NeighbourList, RefusesWhatOneWordCannotHold) {
  NeighbourList nl;
  EXPECT_THROW(nl.clear(1e-3, 1, std::size_t{1} << 27), std::length_error);  // 2 bits leave 26 for the index
  EXPECT_THROW(nl.clear(1e-3, 200, 10), std::length_error);                   // beyond 8 bits per axis
  nl.clear(1e-3, 1, std::size_t{1} << 26);
  EXPECT_EQ(nl.image_bits(), 2);
  nl.clear(1e-3, 5, 1000);
  EXPECT_EQ(nl.image_bits(), 4);
  EXPECT_THROW(nl.add(1u << 24, 0, 0, 0), std::length_error);  // 4 bits leave 20
}

TEST(NeighbourList, VerletEqualsBruteForceFarBeyondTheBoxEdge) {
  // cutoff + skin = 3.65 L: images up to 4 box edges away (4 bits per axis).
  const double edge = 1e-3, cutoff = 3.6 * edge, skin = 0.05 * edge;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, edge);
  Particles p;
  for (int i = 0; i < 12; ++i) p.push_back({u(rng), u(rng), u(rng)}, {}, 1e-6, 2000, i);
  VerletCellStrategy strategy({cutoff, skin});
  NeighbourList verlet, brute;
  strategy.build(p, Box::cube(edge), verlet);
  brute.build_brute_force(p, Box::cube(edge), cutoff + skin);
  EXPECT_EQ(verlet.image_bits(), 4);
  ASSERT_EQ(verlet.entries(), brute.entries());
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::vector<std::tuple<std::uint32_t, double, double, double>> a, b;
    verlet.for_each_partner(i, [&](std::uint32_t j, const Vec3& s) { a.emplace_back(j, s.x, s.y, s.z); });
    brute.for_each_partner(i, [&](std::uint32_t j, const Vec3& s) { b.emplace_back(j, s.x, s.y, s.z); });
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    EXPECT_EQ(a, b) << i;
  }
}

TEST(NeighbourList, VerletRebuildChargesEachParticleItsOwnGrowth) {
  // With oscillation bounds (averaged integrator, docs/averaged.md 2) a pair is listed within
  // r_c + skin + min(e_i + e_j, h_i + h_j). A particle that grows (a merge) takes its radius
  // growth and the growth of its bounds from the skin of its own pairs only: one grown particle
  // and one displaced one fit where charging the largest growth to every pair would not.
  const double edge = 2e-3, cutoff = 4e-4, skin = 1e-4;
  auto bounds = [](double radius_m, double) { return std::pair{50.0 * radius_m, 50.0 * radius_m}; };  // [m]
  auto setup = [&](Particles& p, VerletCellStrategy& s, NeighbourList& list) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0.0, edge);
    for (int i = 0; i < 60; ++i) p.push_back({u(rng), u(rng), u(rng)}, {}, 1e-6, 2000, i);
    s.set_motion_margin(2.0 * 50.0 * 3e-6);  // the largest pair margin the test reaches
    s.set_oscillation_bounds(bounds);
    ASSERT_TRUE(s.update(p, Box::cube(edge), list));
  };
  {
    Particles p;
    VerletCellStrategy s({cutoff, skin});
    NeighbourList list;
    setup(p, s, list);
    p.radius[0] = 1.8e-6;  // bounds +40 um, radius +0.8 um: takes 40.8 um
    p.x[1] += 2e-5;        // takes 20 um: 60.8 < 95 um (charged to every pair: 102 um)
    EXPECT_FALSE(s.update(p, Box::cube(edge), list));
    EXPECT_EQ(s.renewals(), 0);  // the test passed: no row renewed
    // Every pair within its current reach is still listed.
    const Box box = Box::cube(edge);
    for (std::size_t i = 0; i < p.size(); ++i) {
      std::vector<char> listed(p.size(), 0);
      list.for_each_partner(i, [&](std::uint32_t j, const Vec3&) { listed[j] = 1; });
      for (std::size_t j = 0; j < p.size(); ++j) {
        if (j == i) continue;
        const double reach = cutoff + std::min(bounds(p.radius[i], 0).first + bounds(p.radius[j], 0).first,
                                               bounds(p.radius[i], 0).second + bounds(p.radius[j], 0).second);
        if (norm(box.minimum_image(p.position(i) - p.position(j))) <= reach) {
          EXPECT_TRUE(listed[j]) << i << ", " << j;
        }
      }
    }
  }
  {
    Particles p;
    VerletCellStrategy s({cutoff, skin});
    NeighbourList list;
    setup(p, s, list);
    p.radius[0] = 2.6e-6;  // takes 81.6 um; with the 20 um of particle 1 more than 95 um
    p.x[1] += 2e-5;
    // The test fails; renewing particle 0's rows (verlet_repair.cpp) mends it without a build.
    EXPECT_FALSE(s.update(p, Box::cube(edge), list));
    EXPECT_EQ(s.renewals(), 1);
  }
}
