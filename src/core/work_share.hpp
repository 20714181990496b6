#pragma once
// Work shared among processes, as the simulation loop sees it (implemented in src/parallel for
// MPI runs; absent in a single process). Every process holds the whole particle state; each
// computes the rows, rates and integration of the particles it owns, and these hooks complete
// what it computed with the other processes' parts, so that every process continues from the
// same state and the physics does not know how many there are.
#include <cstdint>
#include <span>
#include <vector>

#include "core/contact.hpp"
#include "core/integrator.hpp"
#include "physics/effect.hpp"

namespace sonodem {

// A per-particle (or per-member) array seen as blocks of `bytes` each: block b starts at
// data + b * bytes.
struct SharedColumn {
  void* data;
  std::size_t bytes;
};

class WorkShare {
 public:
  virtual ~WorkShare() = default;
  // The owning process of each particle since the last neighbour-list build, and this process's
  // rank.
  virtual const std::vector<int>& owners() const = 0;
  virtual int rank() const = 0;
  // Block b of every column is computed by process owner[b]; afterwards every process holds
  // every block (one collective call for all the columns).
  virtual void share_blocks(std::span<const SharedColumn> columns, const std::vector<int>& owner) = 0;
  // The sum over the processes (counts of pair evaluations).
  virtual std::uint64_t sum(std::uint64_t v) = 0;
  // The smallest of every process's v (the averaged integrator's step limit and first contact).
  virtual double min(double v) = 0;
  // After each contact search over the owned candidates: every process's pairs, sorted by (i, j).
  virtual void share_pairs(std::vector<ContactPair>& pairs) = 0;

  // After each force evaluation: the owners' rates of every particle on every process, and the
  // total count of pair evaluations.
  void share_rates(Rates& r, std::uint64_t& pair_evaluations) {
    const SharedColumn columns[] = {{r.ux.data(), 8}, {r.uy.data(), 8}, {r.uz.data(), 8}, {r.beta.data(), 8},
                                    {r.ax.data(), 8}, {r.ay.data(), 8}, {r.az.data(), 8}};
    share_blocks(columns, owners());
    pair_evaluations = sum(pair_evaluations);
  }
};

// The owner of each of the n particles, when `share` divides them among processes (its owners
// are those of the current list); nullptr in a single process.
inline const int* owners_of(const WorkShare* share, std::size_t n) {
  return share && share->owners().size() == n ? share->owners().data() : nullptr;
}

// The particles process `share` computes (all of them in a single process), in index order.
inline void owned_particles(const WorkShare* share, std::size_t n, std::vector<std::uint32_t>& out) {
  out.clear();
  const int* owner = owners_of(share, n);
  for (std::size_t i = 0; i < n; ++i)
    if (!owner || owner[i] == share->rank()) out.push_back(static_cast<std::uint32_t>(i));
}

}  // namespace sonodem
