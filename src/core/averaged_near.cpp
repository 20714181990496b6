// Near-pair correction of the period-averaged integrator (docs/averaged.md 2,
// `integrator.corrector_reach`). A corrector pass changes the path of each particle by a small
// fraction of its swing; the effect of a partner at distance r changes by about that fraction of
// the path over r, so the far partners' part barely moves between passes while a step's
// evaluations are mostly theirs (the partners within r grow as r^3). The first evaluation of a
// step is made over all the rows, and over the near pairs alone; their difference, the far part,
// is held; the corrector passes evaluate only the near pairs and add the far part back.
#include <algorithm>
#include <cstdint>
#include <iterator>
#include <limits>

#include "core/averaged_integrator.hpp"
#include "core/averaged_phase.hpp"
#include "core/simulation.hpp"

namespace sonodem {

using averaged::kParallelThreshold;
using averaged::kPerPhase;

void AveragedIntegrator::find_near_pairs(const Simulation& sim) {
  const Particles& p = sim.particles();
  const NeighbourList& list = spans_.enabled() ? spans_.active_list() : sim.neighbour_list();
  const std::vector<char>* rows = spans_.enabled() ? spans_.active_flags() : nullptr;
  near_rows_.copy_within(list, p, params_.corrector_reach_m, rows);  // at the step start's mean positions
  near_rows_.sources(near_sources_);
  near_placed_.clear();
  if (close_.any())
    std::set_union(near_sources_.begin(), near_sources_.end(), close_sources_.begin(), close_sources_.end(),
                   std::back_inserter(near_placed_));
  else
    near_placed_ = near_sources_;
  far_slot_.assign(p.size(), std::numeric_limits<std::uint32_t>::max());
  std::uint32_t slots = 0;
  for (const std::uint32_t i : owned_)
    if (evaluated(i)) far_slot_[i] = slots++;
  far_.resize(static_cast<std::size_t>(slots) * static_cast<std::size_t>(params_.phase_points) * kPerPhase);
}

void AveragedIntegrator::hold_far(std::size_t q, const EffectSums& full, const EffectSums& near) {
  const std::size_t nq = static_cast<std::size_t>(params_.phase_points);
#pragma omp parallel for schedule(static) if (owned_.size() >= kParallelThreshold)
  for (std::size_t k = 0; k < owned_.size(); ++k) {
    const std::uint32_t i = owned_[k];
    if (far_slot_[i] == std::numeric_limits<std::uint32_t>::max()) continue;
    float* f = &far_[(far_slot_[i] * nq + q) * kPerPhase];
    f[0] = static_cast<float>(full.wx[i] - near.wx[i]);
    f[1] = static_cast<float>(full.wy[i] - near.wy[i]);
    f[2] = static_cast<float>(full.wz[i] - near.wz[i]);
    f[3] = static_cast<float>(full.fx[i] - near.fx[i]);
    f[4] = static_cast<float>(full.fy[i] - near.fy[i]);
    f[5] = static_cast<float>(full.fz[i] - near.fz[i]);
  }
}

void AveragedIntegrator::add_far(std::size_t q, EffectSums& sums) const {
  const std::size_t nq = static_cast<std::size_t>(params_.phase_points);
#pragma omp parallel for schedule(static) if (owned_.size() >= kParallelThreshold)
  for (std::size_t k = 0; k < owned_.size(); ++k) {
    const std::uint32_t i = owned_[k];
    if (far_slot_[i] == std::numeric_limits<std::uint32_t>::max()) continue;
    const float* f = &far_[(far_slot_[i] * nq + q) * kPerPhase];
    sums.wx[i] += f[0]; sums.wy[i] += f[1]; sums.wz[i] += f[2];
    sums.fx[i] += f[3]; sums.fy[i] += f[4]; sums.fz[i] += f[5];
  }
}

}  // namespace sonodem
