#pragma once
// Close pairs of the period-averaged integrator (docs/averaged.md 2, "Close pairs"). Two particles
// of unequal size oscillate against each other; when that relative oscillation carries them past
// each other at a distance small against its own amplitude, the pair's wake and forces are sharply
// peaked in phase, narrower than one of the Q phase intervals, and Q points alias them (the
// averaged scheme then agglomerates too fast). Such pairs are evaluated again at K sub-points of
// every interval, and their particles integrated over the K Q sub-steps; the other pairs of those
// particles keep their Q-point values.
#include <cstdint>
#include <vector>

#include "core/aligned.hpp"
#include "core/box.hpp"
#include "core/neighbours.hpp"
#include "core/particles.hpp"

namespace sonodem {

struct ClosePairParams {
  int points = 3;               // K sub-points per phase interval for close pairs (1: off)
  double sweep_fraction = 0.2;  // close: relative sweep per interval > this fraction of the closest distance
};

class ClosePairs {
 public:
  // Selects the entries of `list` whose relative oscillation, of amplitude A_ij [m] (from `amplitude`,
  // the first-harmonic displacement amplitudes (x cos, x sin, z cos, z sin) per particle [m]),
  // sweeps 2 pi A_ij / Q per interval, more than sweep_fraction of max(|d| - 2 A_ij, R_i + R_j),
  // with d the mean separation at the step start. The test is symmetric in i and j, so a close
  // pair is in both rows. Rows that are empty in `list` (another process's) stay empty.
  void select(const Particles& p, const NeighbourList& list, const std::vector<double>& amplitude,
              int phase_points, const ClosePairParams& params);
  // Marks particle i a member (another process selected its row): call finish_members() after.
  void set_member(std::size_t i) { slot_[i] = 0; }
  void finish_members();

  const NeighbourList& list() const { return list_; }
  bool any() const { return !members_.empty(); }
  // The particles with at least one close pair, ascending, and each one's index in that order
  // (-1: none).
  const std::vector<std::uint32_t>& members() const { return members_; }
  std::int64_t slot(std::size_t i) const { return slot_[i]; }
  std::size_t particles() const { return slot_.size(); }  // of the last select
  std::uint64_t pairs() const { return list_.entries(); }
  // Whether j is a close partner of i (at any image; i's row is read, so i must be a row this
  // process holds).
  bool holds(std::size_t i, std::uint32_t j) const {
    if (slot_.size() <= i || slot_[i] < 0) return false;
    for (std::uint32_t k = list_.begin(i); k < list_.end(i); ++k)
      if (list_.partner(k) == j) return true;
    return false;
  }

 private:
  static constexpr std::size_t kMinParallelRows = 1024;
  NeighbourList list_;
  std::vector<NeighbourList> blocks_;  // per-thread rows of select (scratch)
  AlignedVector<double> records_;      // the vector test's particle records (scratch, 64 bytes each)
  std::vector<std::uint32_t> members_;
  std::vector<std::int64_t> slot_;
};

}  // namespace sonodem
