// The Verlet list after merges (src/core/verlet_repair.cpp): a merged particle gets a fresh row
// and fresh contact candidates at its new place and size, so the merge costs no rebuild, and the
// list still holds every pair within its reach, at every periodic image, for the particles'
// further motion within the skin.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>
#include <tuple>

#include "core/contact.hpp"
#include "core/verlet_list.hpp"

using namespace sonodem;

namespace {
using Entry = std::tuple<std::uint32_t, long, long, long>;  // j and its image in box edges

// Oscillation bounds e, h [m] from the radius, as in the averaged integrator's lists.
std::pair<double, double> bounds(double r, double) { return {40e-6 * (r / 1e-6) * (r / 1e-6), 30e-6 * (r / 1e-6)}; }

void displace(Particles& p, double at_most, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    Vec3 d{u(rng), u(rng), u(rng)};
    d = (at_most * u(rng) / std::max(norm(d), 1e-12)) * d;  // within a sphere of radius at_most
    p.set_position(i, p.position(i) + d);
  }
}
// Every pair within r_c + its own margin is listed, at its image, exactly once; no entry is
// farther than the widest reach (a wrong image would be); every pair that can touch is a contact
// candidate.
void expect_every_pair_listed(const Particles& p, const Box& box, const NeighbourList& list,
                              const VerletCellStrategy& strategy, double cutoff, double margin, double skin) {
  const double edge = box.edge;
  NeighbourList brute;
  brute.build_brute_force(p, box, cutoff + margin);
  std::size_t needed = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::vector<Entry> row;
    list.for_each_partner(i, [&](std::uint32_t j, const Vec3& s) {
      row.emplace_back(j, std::lround(s.x / edge), std::lround(s.y / edge), std::lround(s.z / edge));
      EXPECT_LE(norm(p.position(i) - p.position(j) - s), cutoff + margin + 3.0 * skin) << i << ", " << j;
    });
    const std::set<Entry> listed(row.begin(), row.end());
    EXPECT_EQ(listed.size(), row.size()) << "a repeated entry in row " << i;
    brute.for_each_partner(i, [&](std::uint32_t j, const Vec3& s) {
      const auto [ei, hi] = bounds(p.radius[i], 0.0);
      const auto [ej, hj] = bounds(p.radius[j], 0.0);
      if (norm(p.position(i) - p.position(j) - s) > cutoff + std::min(ei + ej, hi + hj)) return;
      ++needed;
      const Entry e{j, std::lround(s.x / edge), std::lround(s.y / edge), std::lround(s.z / edge)};
      EXPECT_TRUE(listed.count(e)) << i << ", " << j;
    });
  }
  EXPECT_GT(needed, 100u);
  const std::set<std::pair<std::uint32_t, std::uint32_t>> candidates = [&] {
    std::set<std::pair<std::uint32_t, std::uint32_t>> s;
    for (const ContactPair& c : strategy.contacts_list()) s.insert({c.i, c.j});
    return s;
  }();
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const auto [ei, hi] = bounds(p.radius[i], 0.0);
      const auto [ej, hj] = bounds(p.radius[j], 0.0);
      if (norm(box.minimum_image(p.position(i) - p.position(j))) <= p.radius[i] + p.radius[j] + std::min(ei + ej, hi + hj)) {
        EXPECT_TRUE(candidates.count({i, j})) << i << ", " << j;
      }
    }
}
}  // namespace

// 300 particles of 0.5-2.5 um in a 1 mm box, listed with a 50 um skin and the pair margins of
// particles up to `largest` radius [m], then moved by up to a fifth of the skin.
class VerletRepair : public ::testing::TestWithParam<double> {
 protected:
  const double edge = 1e-3, cutoff = GetParam() * edge, skin = 0.05 * edge;
  const Box box = Box::cube(edge);
  Particles p;
  VerletCellStrategy strategy{{cutoff, skin}};
  NeighbourList list;
  double margin = 0.0;
  std::mt19937_64 rng;

  void start(std::uint64_t seed, double largest) {
    rng.seed(seed);
    std::uniform_real_distribution<double> u(0.0, edge), size(0.5e-6, 2.5e-6);
    for (int i = 0; i < 300; ++i) p.push_back({u(rng), u(rng), u(rng)}, {}, size(rng), 2000, i);
    margin = std::min(2.0 * bounds(largest, 0).first, 2.0 * bounds(largest, 0).second);
    strategy.set_motion_margin(margin);
    strategy.set_oscillation_bounds(bounds);
    ASSERT_TRUE(strategy.update(p, box, list));
    displace(p, 0.2 * skin, rng);
    ASSERT_FALSE(strategy.update(p, box, list));
  }
};

TEST_P(VerletRepair, MergedParticlesCostNoRebuildAndEveryPairStaysListed) {
  // cutoff / L from well below to well above 1/2 (several images of each particle); the margins
  // of the largest pair the merges can make (radii up to 4 um).
  start(21, 4e-6);

  // Merge each of eight particles with its nearest neighbour: each moves to the centre of mass of
  // the pair, half their spacing (about 80 um, more than the 50 um skin), and grows.
  std::vector<ContactPair> pairs;
  for (std::uint32_t i = 0; i < 80; i += 10) {
    std::uint32_t best = i == 0 ? 1 : 0;
    for (std::uint32_t j = 0; j < p.size(); ++j)
      if (j != i && norm(box.minimum_image(p.position(i) - p.position(j))) <
                        norm(box.minimum_image(p.position(i) - p.position(best))))
        best = j;
    pairs.push_back({std::min(i, best), std::max(i, best)});
  }
  MergeMap map;
  const std::size_t merged = merge_clusters(p, box, pairs, &map).size();
  strategy.after_merge(p, box, list, map);
  EXPECT_GE(merged, 6u);
  EXPECT_FALSE(strategy.update(p, box, list));  // the merges took nothing of the skin
  displace(p, 0.2 * skin, rng);  // everyone moves on: at most 0.4 skin for any pair
  ASSERT_FALSE(strategy.update(p, box, list));

  expect_every_pair_listed(p, box, list, strategy, cutoff, margin, skin);
}

TEST_P(VerletRepair, TheFastestDriftersAreRenewedInsteadOfARebuild) {
  start(22, 2.5e-6);
  // Two settle far, more than the skin together: they are renewed, not the whole list.
  p.z[7] -= 0.9 * skin;
  p.z[8] -= 0.5 * skin;
  EXPECT_FALSE(strategy.update(p, box, list));
  EXPECT_EQ(strategy.renewals(), 1);  // the second fits beside the others' 0.2 skin
  displace(p, 0.2 * skin, rng);
  p.z[7] -= 0.3 * skin;
  ASSERT_FALSE(strategy.update(p, box, list));
  expect_every_pair_listed(p, box, list, strategy, cutoff, margin, skin);
  // Beyond what a few renewals can mend, the list is built anew.
  for (std::size_t i = 0; i < 40; ++i) p.z[i] -= 0.6 * skin;
  EXPECT_TRUE(strategy.update(p, box, list));
}

INSTANTIATE_TEST_SUITE_P(CutoffOverEdge, VerletRepair, ::testing::Values(0.1, 0.2, 0.45, 0.6, 1.3));
