// The period-averaged integrator's per-particle effect spans (docs/averaged.md 3,
// effect_spans.hpp): which particles a step evaluates, integrates or lets coast, and what each
// keeps for the steps to come.
#include <fmt/format.h>

#include "core/averaged_integrator.hpp"
#include "core/averaged_phase.hpp"
#include "core/simulation.hpp"

namespace sonodem {

using averaged::kPerPhase;

void AveragedIntegrator::begin_spans(Simulation& sim, int periods) {
  spans_.begin_step(sim.particles(), sim.neighbour_list(), close_, periods);
  repredicted_.clear();
  integrated_.clear();
  for (const std::uint32_t i : owned_) {
    const bool member = close_.slot(i) >= 0;
    if (spans_.active(i) || member) repredicted_.push_back(i);
    if (!spans_.coasts(i, member)) integrated_.push_back(i);
  }
}

// The particles that coast this period move by their extrapolated chord; the others' chords and
// contact paths are recorded for their coasting periods to come (effect_spans.hpp).
void AveragedIntegrator::coast_and_record(Simulation& sim, int periods) {
  Particles& p = sim.mutable_particles();
  const std::size_t nq = static_cast<std::size_t>(params_.phase_points);
  const double span = periods * sim.dt();  // [s]
  std::size_t next = 0;                    // integrated_ is a sorted subset of owned_
  for (const std::uint32_t i : owned_) {
    const bool integrated = next < integrated_.size() && integrated_[next] == i;
    if (integrated) ++next;
    float* path = &path_[i * nq * 3];
    if (integrated) {
      if (close_.slot(i) >= 0) continue;  // a member's contact path is in fine_; it never coasts
      if (periods == 1) spans_.record_motion(i, &chord_[3 * i], path, path_max_[i], sim.dt());
      else spans_.forget_motion(i);
      continue;
    }
    double chord[3];
    spans_.coast(i, chord, path, path_max_[i]);
    const PeriodicState& s = *state_of_[i];
    p.x[i] += s.mean_x() * span + chord[0];
    p.y[i] += chord[1];
    p.z[i] += s.mean_z() * span + chord[2];
  }
}

void AveragedIntegrator::keep_effects(const Simulation& sim) {
  const Particles& p = sim.particles();
  const std::size_t nq = static_cast<std::size_t>(params_.phase_points);
  std::vector<float> far(nq * kPerPhase);
  spans_.store(p, owned_, sim.physics().gas.viscosity, [&](std::size_t i) -> const float* {
    const std::int64_t m = close_.slot(i);
    if (m < 0) return &per_phase_[i * nq * kPerPhase];
    // A close-pair member keeps its other pairs' part, less the body forces as per_phase_.
    const double body = body_force_[i];
    const double* base = &close_base_[static_cast<std::size_t>(m) * nq * kPerPhase];
    for (std::size_t k = 0; k < nq * kPerPhase; ++k) far[k] = static_cast<float>(base[k] - (k % 6 == 5 ? body : 0.0));
    return far.data();
  });
}

// Late in a volume run most particles are close-pair members (74 % of 10^5 particles at 1 s,
// 22 % at the start): what the step costs and holds then (docs/performance.md).
std::string AveragedIntegrator::end_summary() const {
  const std::size_t n = close_.particles();
  if (n == 0) return {};
  auto percent = [n](std::size_t k) { return 100.0 * static_cast<double>(k) / static_cast<double>(n); };
  const std::size_t members = close_.members().size();
  std::string s = fmt::format("averaged integrator, last step: {} close-pair members ({:.1f} % of the particles, "
                              "evaluated at {} sub-points per phase interval)",
                              members, percent(members), params_.close_pairs.points);
  if (spans_.enabled())
    s += fmt::format("; {:.1f} % evaluated, {:.1f} % integrated (effect spans; the others coast)",
                     percent(spans_.active_count()), percent(integrated_.size()));
  return s;
}

}  // namespace sonodem
