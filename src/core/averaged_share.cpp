// The period-averaged integrator on several processes (docs/mpi.md, "The period-averaged
// integrator on several ranks"): each process evaluates the effects on the rows of its own
// particles and integrates them; the paths and end states they give are then shared, so that
// every process continues from the same state, bit for bit as in one process.
#include <algorithm>

#include "core/averaged_integrator.hpp"
#include "core/simulation.hpp"
#include "core/work_share.hpp"

namespace sonodem {

void AveragedIntegrator::find_owned(Simulation& sim) {
  const WorkShare* share = sim.work_share();
  const std::size_t n = sim.particles().size();
  owned_particles(share, n, owned_);
  owner_ = owners_of(share, n);
  rank_ = share ? share->rank() : 0;
  member_owner_.clear();
  for (const std::uint32_t i : close_.members()) member_owner_.push_back(owner_ ? owner_[i] : rank_);
  list_sources_ = sim.own_rows_sources();
  if (close_.any()) close_.list().sources(close_sources_);
  // Only the members the own close rows read are placed at the sub-points (all in one process).
  member_read_.clear();
  for (const std::uint32_t i : close_.members())
    member_read_.push_back(std::binary_search(close_sources_.begin(), close_sources_.end(), i));
}

void AveragedIntegrator::share_owned(Simulation& sim, bool commit, bool paths) {
  WorkShare* share = sim.work_share();
  if (!share || !owner_) return;
  const std::size_t nq = static_cast<std::size_t>(params_.phase_points);
  Particles& p = sim.mutable_particles();
  std::vector<SharedColumn> columns;
  if (paths) columns.push_back({per_phase_.data(), nq * 6 * sizeof(float)});
  if (commit) {
    for (std::vector<double>* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &path_max_})
      columns.push_back({v->data(), sizeof(double)});
    columns.push_back({path_.data(), nq * 3 * sizeof(float)});
  }
  share->share_blocks(columns, share->owners());
  if (close_.any()) {
    const SharedColumn fine{fine_.data(), fine_stride() * sizeof(float)};
    share->share_blocks(std::span(&fine, 1), member_owner_);
  }
}

// Effect spans under MPI (effect_spans.hpp): each particle's span block (its kept effects, its
// span, its motion) is written by its owner (store, record_motion) and by every rank alike (the
// count-down and the caps, which every rank applies for every pair). The owners' blocks are
// copied onto every rank before they are kept, so that a particle whose owner changes at a
// list build finds its block on the new owner, as one process has it.
void AveragedIntegrator::share_spans(const Simulation& sim) {
  WorkShare* share = sim.work_share();
  if (!share || !owner_) return;
  const SharedColumn blocks{spans_.blocks(), spans_.block_floats() * sizeof(float)};
  share->share_blocks(std::span(&blocks, 1), share->owners());
}

}  // namespace sonodem
