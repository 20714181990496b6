#pragma once
// Work shared among processes, as the simulation loop sees it (implemented in src/parallel for
// MPI runs; absent in a single process). Every process holds the whole particle state; each
// computes the rows of the particles it owns, and these hooks complete what it computed with
// the other processes' parts, so that every process continues from the same state and the physics
// does not know how many there are.
#include <cstdint>
#include <vector>

#include "core/contact.hpp"
#include "core/integrator.hpp"
#include "physics/effect.hpp"

namespace sonodem {

class WorkShare {
 public:
  virtual ~WorkShare() = default;
  // After each force evaluation: the owners' rates of every particle on every process, and the
  // total count of pair evaluations.
  virtual void share_rates(Rates& rates, std::uint64_t& pair_evaluations) = 0;
  // The same for the raw effect sums (the averaged integrator's phase points).
  virtual void share_sums(EffectSums& sums) = 0;
  // The smallest of every process's v (the averaged integrator's step limit and first contact).
  virtual double min(double v) = 0;
  // After each contact search over the owned candidates: every process's pairs, sorted by (i, j).
  virtual void share_pairs(std::vector<ContactPair>& pairs) = 0;
};

}  // namespace sonodem
