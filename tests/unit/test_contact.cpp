// docs/model.md section 8: contact along the step, and merging that conserves mass, volume and
// momentum.
#include <gtest/gtest.h>

#include "core/contact.hpp"
#include "physics/gas.hpp"

using namespace sonodem;

TEST(Contact, SweptTestCatchesAPassThatEndsApart) {
  // The particles cross within one step; neither end of the step is in contact.
  EXPECT_TRUE(swept_contact({-20e-6, 1e-6, 0}, {20e-6, 1e-6, 0}, 4e-6));
  EXPECT_FALSE(swept_contact({-20e-6, 5e-6, 0}, {20e-6, 5e-6, 0}, 4e-6));
  EXPECT_FALSE(swept_contact({10e-6, 0, 0}, {20e-6, 0, 0}, 4e-6));  // moving apart
  EXPECT_TRUE(swept_contact({10e-6, 0, 0}, {3e-6, 0, 0}, 4e-6));    // ends in contact
}

TEST(Contact, FindsSweptContactsAcrossThePeriodicBoundary) {
  const Box box = Box::cube(1e-3);
  Particles p;
  p.push_back({0.999e-3, 0.5e-3, 0.5e-3}, {}, 2e-6, 2000, 0);
  p.push_back({0.001e-3, 0.5e-3, 0.5e-3}, {}, 2e-6, 2000, 1);  // 2 um apart through the boundary
  for (int i = 0; i < 30; ++i) p.push_back({0.1e-3 + 0.03e-3 * i, 0.2e-3, 0.7e-3}, {}, 1e-6, 2000, 2 + i);
  StepStart start;
  start.capture(p);
  EXPECT_EQ(find_swept_contacts(start, p, box), (std::vector<ContactPair>{{0, 1}}));
}

namespace {
struct Totals {
  double mass = 0, volume = 0;
  Vec3 momentum;
};
Totals totals(const Particles& p) {
  Totals t;
  for (std::size_t i = 0; i < p.size(); ++i) {
    t.mass += p.mass(i);
    t.volume += p.volume(i);
    t.momentum += p.mass(i) * p.velocity(i);
  }
  return t;
}
}  // namespace

TEST(Merge, ClusterConservesMassVolumeMomentum) {
  Particles p;
  p.push_back({0, 0, 0}, {0.1, 0, 0}, 2e-6, 2400, 7);
  p.push_back({3.9e-6, 0, 0}, {-0.2, 0.05, 0}, 2e-6, 2000, 3);
  p.push_back({7.0e-6, 0, 0}, {0.0, 0, 0.3}, 1.5e-6, 2600, 5);
  p.push_back({100e-6, 0, 0}, {0.0, 0, 0}, 1e-6, 2600, 1);  // not in contact
  const Totals before = totals(p);
  const auto events = merge_clusters(p, Box::open(), {{0, 1}, {1, 2}});
  ASSERT_EQ(events.size(), 1u);
  ASSERT_EQ(p.size(), 2u);
  const Totals after = totals(p);
  EXPECT_NEAR(after.mass, before.mass, 1e-15 * before.mass);
  EXPECT_NEAR(after.volume, before.volume, 1e-14 * before.volume);
  EXPECT_NEAR(norm(after.momentum - before.momentum), 0.0, 1e-15 * norm(before.momentum));
  EXPECT_EQ(p.id[0], 3);  // lowest persistent id of the cluster
  EXPECT_EQ(p.id[1], 1);  // the others keep their order
  EXPECT_EQ(events[0].member_ids, (std::vector<std::int64_t>{3, 5, 7}));
  EXPECT_NEAR(p.radius[0], std::cbrt(8e-18 + 8e-18 + 3.375e-18), 1e-20);
}

TEST(Merge, CentreOfMassThroughThePeriodicBoundary) {
  const Box box = Box::cube(1e-3);
  Particles p;
  p.push_back({0.9995e-3, 0.5e-3, 0.5e-3}, {}, 1e-6, 2000, 0);
  p.push_back({0.0005e-3, 0.5e-3, 0.5e-3}, {}, 1e-6, 2000, 1);
  const auto events = merge_clusters(p, box, {{0, 1}});
  ASSERT_EQ(events.size(), 1u);
  // Equal masses: the centre is on the boundary, not in the middle of the box.
  EXPECT_NEAR(box.minimum_image(events[0].position - Vec3{0, 0.5e-3, 0.5e-3}).x, 0.0, 1e-15);
}
