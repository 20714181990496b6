#pragma once
// Contact detection along the step and merging (docs/model.md section 8).
#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace sonodem {

struct ContactPair {
  std::uint32_t i, j;  // i < j
  friend bool operator==(const ContactPair&, const ContactPair&) = default;
};

// True when the straight relative path from d0 to d1 (separation vectors at the start and end of
// the step [m]) comes within contact_distance [m]: closest approach, not only the end points.
bool swept_contact(const Vec3& d0, const Vec3& d1, double contact_distance);

// Positions at the start of a step, unwrapped, for the swept test.
struct StepStart {
  std::vector<double> x, y, z;
  void capture(const Particles& p);
};

// All pairs that touch during the step: the start positions in `start`, the end positions
// (before any wrapping) in `p`. Cell lists in periodic boxes, all pairs in open ones; or only the
// given candidate pairs when a neighbour strategy keeps such a list. Sorted by (i, j).
std::vector<ContactPair> find_swept_contacts(const StepStart& start, const Particles& p, const Box& box,
                                             const std::vector<ContactPair>* candidates = nullptr);

// Pairs that overlap at the current positions, |x_i - x_j| <= R_i + R_j (minimum image).
std::vector<ContactPair> find_overlaps(const Particles& p, const Box& box,
                                       const std::vector<ContactPair>* candidates = nullptr);

struct MergeEvent {
  std::int64_t kept_id;               // lowest persistent id of the cluster
  std::vector<std::int64_t> member_ids;  // all ids of the cluster, ascending
  double radius;                      // of the merged sphere [m]
  Vec3 position;                      // centre of mass [m], wrapped into the box
};

// How indices change in a merge: new_index[k] is the new index of particle k, or UINT32_MAX when
// it was absorbed; survivor[k] is the new index of the particle that now holds k's mass.
struct MergeMap {
  std::vector<std::uint32_t> new_index;
  std::vector<std::uint32_t> survivor;
};

// Groups the pairs into clusters (union-find) and merges each cluster into one sphere that
// conserves mass, volume and momentum; removes the absorbed particles, keeping the order of the
// rest.
std::vector<MergeEvent> merge_clusters(Particles& p, const Box& box, const std::vector<ContactPair>& pairs,
                                       MergeMap* map = nullptr);

}  // namespace sonodem
