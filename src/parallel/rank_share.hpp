#pragma once
// Work of a volume run shared among the ranks of a Comm ("replicated data, decomposed work"):
// every rank holds the whole particle state; the rows of the neighbour list (the wake, every
// other pair effect, the contact candidates), which are nearly all of the cost, are built and
// evaluated only by the owner of each particle, the rank of the brick of the Domain that holds it
// at the last list build, which also computes its rates (and, where the integrator allows, advances
// it). Each row is computed exactly as in one process, in the same partner order, so the results
// do not depend on the rank count; what the owners computed (rates, states, paths) and the contact
// pairs are then copied onto every rank (in place: Comm::share_regions; the pairs by MPI_Allgatherv).
#include "core/neighbours.hpp"
#include "core/verlet_list.hpp"
#include "core/work_share.hpp"
#include "parallel/comm.hpp"
#include "parallel/domain.hpp"

namespace sonodem {

// The index ranges [begin, end) of consecutive particles with one owner, in index order.
struct OwnerRun {
  std::size_t begin, end;
  int rank;
};
void owner_runs(const std::vector<int>& owner, std::vector<OwnerRun>& out);

class RankShare final : public WorkShare {
 public:
  // Partitions the strategy's rows among the ranks of comm by the bricks of domain.
  RankShare(Comm& comm, const Domain& domain, VerletCellStrategy& strategy);

  const std::vector<int>& owners() const override { return strategy_.owners(); }
  int rank() const override { return comm_.rank(); }
  void share_blocks(std::span<const SharedColumn> columns, const std::vector<int>& owner) override;
  std::uint64_t sum(std::uint64_t v) override { return comm_.sum(v); }
  double min(double v) override { return comm_.min(v); }
  void share_pairs(std::vector<ContactPair>& pairs) override;

  const Domain& domain() const { return domain_; }
  Comm& comm() { return comm_; }

 private:
  Comm& comm_;
  Domain domain_;
  VerletCellStrategy& strategy_;
  std::vector<OwnerRun> runs_;
  std::vector<std::vector<Region>> regions_;  // share_blocks: each rank's blocks
  std::vector<char> send_;                    // share_pairs
};

// Collective: every rank's contact candidates, sorted and unique, on rank 0 (empty elsewhere).
std::vector<ContactPair> gather_contacts(Comm& comm, const VerletCellStrategy& strategy);

}  // namespace sonodem
