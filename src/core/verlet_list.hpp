#pragma once
// Verlet neighbour lists built from cell lists, for periodic volumes (issue: 3D volumes).
//
// At a build, positions are wrapped into the box and the particles are sorted by cell, so that
// the partners of a particle come as long runs of consecutive indices. The list holds every
// image of every particle within r_c + skin (all images when r_c > L/2), and a contact list holds
// the pairs within R_i + R_j + skin. Because all particles oscillate together with the gas, the
// rebuild test uses each particle's displacement since the build minus the mean displacement:
// the list stays valid while the two largest such deviations, plus one step of motion and the
// radius growth by merges, stay below the skin. Merged particles, and the few that took most when
// the test fails, get renewed rows instead of a rebuild (verlet_repair.cpp).
#include <functional>
#include <iosfwd>

#include "core/simulation.hpp"

namespace sonodem {

struct VerletParams {
  double cutoff_m = 0.0;  // r_c [m]
  double skin_m = 0.0;    // [m]
};

class VerletCellStrategy final : public NeighbourStrategy {
 public:
  explicit VerletCellStrategy(const VerletParams& p) : params_(p) {}

  bool update(Particles& p, const Box& box, NeighbourList& list) override;
  void after_merge(Particles& p, const Box& box, NeighbourList& list, const MergeMap& map) override;
  const std::vector<ContactPair>* contact_candidates() const override { return &contacts_; }
  void set_motion_margin(double margin_m) override { margin_m_ = margin_m; }
  void set_oscillation_bounds(OscillationBounds b) override { bounds_ = std::move(b); }
  double built_margin() const override { return built_margin_m_; }
  void restore_built_margin(double m) override { built_margin_m_ = margin_m_ = m; }

  const VerletParams& params() const { return params_; }
  // Rows renewed instead of rebuilt so far (merged particles and the fastest drifters).
  std::int64_t renewals() const { return renewals_; }
  // Builds unconditionally (also used by tests against the brute-force list).
  void build(Particles& p, const Box& box, NeighbourList& list);

  void save(std::ostream& out) const;
  void load(std::istream& in);

  // Several processes (src/parallel): this one builds the rows and contact candidates of the
  // particles it owns, rank_of(wrapped position at the build) == rank; the others' rows stay empty.
  // With `gather` (every process's bytes, concatenated in rank order), the rebuild test is split
  // among the processes too.
  using Gather = std::function<std::vector<char>(const std::vector<char>&)>;
  void set_partition(int rank, std::function<int(const Vec3&)> rank_of, Gather gather = {});
  bool partitioned() const { return static_cast<bool>(rank_of_); }
  int rank() const { return rank_; }
  // Owner rank of each particle since the last build (empty when not partitioned).
  const std::vector<int>& owners() const { return owner_; }
  const std::vector<ContactPair>& contacts_list() const { return contacts_; }
  std::vector<ContactPair>& mutable_contacts() { return contacts_; }
  // After a load: keeps only this rank's contact candidates (read_checkpoint has read only this
  // rank's rows of the list).
  void keep_own_contacts();
  // After a load: keep[i] = 1 for the rows of this rank's particles (owners from the positions of
  // the last build, which the loaded reference arrays hold); empty when not partitioned.
  std::vector<char> own_rows();

 private:
  bool needs_rebuild(const Particles& p) const;
  // The mean displacement of the particles since the build [m]: all particles oscillate with the
  // gas, and only the deviations from it move pairs apart. Under MPI, every_particle_here: from
  // this process's copy of every particle (after merges, which every process makes alike), else
  // from each process's own particles, gathered.
  Vec3 mean_displacement(const Particles& p, bool every_particle_here) const;
  // What particle i can take of the skin of any of its pairs [m], given that mean.
  double take(const Particles& p, std::size_t i, const Vec3& mean) const;
  // Rows renewed instead of a rebuild (verlet_repair.cpp): the rows and contact candidates of the
  // particles with renewed[i] != 0 are searched anew at their place and size now, and they take
  // nothing of the skin from here on. `dropped`: their old entries are already out of the list
  // (after_merge's remap drops them in the same pass).
  // The mean displacement [m] and each particle's take of the skin [m] (take()), computed once for
  // the choice of the particles to renew and their renewal.
  struct Takes {
    Vec3 mean;
    std::vector<double> taken;
  };
  Takes takes(const Particles& p) const;
  void renew(const Particles& p, const Box& box, NeighbourList& list, const std::vector<char>& renewed, bool dropped,
             Takes t);
  // When the rebuild test fails: renews the fewest particles (at most max_renewed) that let the
  // others pass it; false when that is not enough (or the margin grew), and the list is rebuilt.
  bool renew_fastest(const Particles& p, const Box& box, NeighbourList& list);
  // At most N / 8192 renewed rows per test, and at least 24: the particles that take most of the
  // skin are a fixed fraction of a sample, so a fixed number would rebuild a larger sample more
  // often. (docs/volume.md, "Renewed rows", for the measurements.)
  static std::size_t max_renewed(std::size_t n) { return std::max<std::size_t>(24, n / 8192); }

  VerletParams params_;
  double margin_m_ = 0.0;        // see set_motion_margin [m]
  double built_margin_m_ = 0.0;  // the margin the list was built with [m]
  bool built_ = false;
  std::int64_t renewals_ = 0;  // rows renewed since construction (not checkpointed: a statistic)
  std::vector<double> ref_x_, ref_y_, ref_z_;  // positions at the last build [m]
  std::vector<double> ref_r_;                  // radii at the last build [m]
  std::vector<ContactPair> contacts_;
  OscillationBounds bounds_;                   // see set_oscillation_bounds; empty: one margin
  std::vector<double> bound_e_, bound_h_;      // the bounds per particle at the build [m] (scratch)
  int rank_ = 0;
  std::function<int(const Vec3&)> rank_of_;
  Gather gather_;
  std::vector<int> owner_;
  // Build scratch, kept so that rebuilds do not allocate.
  std::vector<NeighbourList> blocks_;
  std::vector<std::vector<ContactPair>> block_contacts_;
  std::vector<std::uint32_t> cell_of_, cell_start_, order_;
};

}  // namespace sonodem
