// The contact search of the period-averaged integrator (docs/averaged.md 4) and the step limit it
// sets (docs/averaged.md 3).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/averaged_integrator.hpp"
#include "core/averaged_phase.hpp"
#include "core/simulation.hpp"

namespace sonodem {

using averaged::kParallelThreshold;

std::size_t AveragedIntegrator::path_points(std::size_t i) const {
  // A member's path is kept at the sub-step ends.
  return static_cast<std::size_t>(params_.phase_points) * (close_.slot(i) >= 0 ? fine_points() : 1);
}

// The deviation path of particle i off its chord at the fraction f of a period (linear between
// the sub-step ends; zero at the period's ends).
Vec3 AveragedIntegrator::path_offset(std::size_t i, double f) const {
  const std::int64_t member = close_.slot(i);
  const std::size_t nq = path_points(i);
  const double u = std::clamp(f, 0.0, 1.0) * static_cast<double>(nq);
  const auto q = std::min(static_cast<std::size_t>(u), nq - 1);
  const double w = u - static_cast<double>(q);
  const float* b = member >= 0 ? &fine_[static_cast<std::size_t>(member) * fine_stride() + q * 3] : &path_[(i * nq + q) * 3];
  const Vec3 end{b[0], b[1], b[2]};
  const Vec3 begin = q == 0 ? Vec3{} : Vec3{b[-3], b[-2], b[-1]};
  return begin + w * (end - begin);
}

const double* AveragedIntegrator::sample_table(const PeriodicState& s, double period) {
  if (const auto it = sample_tables_.find(&s); it != sample_tables_.end()) return it->second.data();
  if (sample_tables_.size() >= kSampleTables) return nullptr;
  const int samples = params_.contact_samples;
  std::vector<double>& t = sample_tables_[&s];
  t.assign(2 * static_cast<std::size_t>(samples + 1), 0.0);
  for (int k = 1; k <= samples; ++k) {  // as contacts() forms cos_at and sin_at
    const double x = s.omega * (period * k / samples);
    s.displacement_at(std::cos(x), std::sin(x), t[2 * k], t[2 * k + 1]);
  }
  return t.data();
}

std::vector<ContactPair> AveragedIntegrator::contacts(const Simulation& sim, double* first_contact_s) {
  PhaseTimer timer(const_cast<Simulation&>(sim).mutable_phase_times(), PhaseTimes::contacts);
  const Particles& p = sim.particles();
  const StepStart& st = sim.step_start();
  const Box& box = sim.box();
  const std::size_t n = p.size();
  const double period = sim.dt(), t_start = sim.time() - periods_ * period;
  const int samples = params_.contact_samples;
  // What the search finds, per thread: minima and lists, which combine exactly in any order.
  struct Found {
    double allowed = 0.0;                 // periods for the next step
    double first = std::numeric_limits<double>::max();  // time of the first contact [s]
    std::vector<ContactPair> touching;
    std::vector<ContactPair> capped;      // both evaluated at the next step (effect spans)
  };
  Found none;
  none.allowed = static_cast<double>(params_.max_periods);
  if (spans_.enabled()) spans_.count_down(periods_);
  // cos and sin of omega tau at the samples of a period, shared by every pair (one frequency).
  const double omega = n > 0 ? state_of_[0]->omega : 0.0;
  std::vector<double> cos_at(samples + 1), sin_at(samples + 1);
  for (int k = 1; k <= samples; ++k) {
    const double x = omega * (period * k / samples);
    cos_at[k] = std::cos(x);
    sin_at[k] = std::sin(x);
  }
  auto test = [&](std::uint32_t i, std::uint32_t j, Found& out) {
    const Vec3 d0 = box.minimum_image(Vec3{st.x[i] - st.x[j], st.y[i] - st.y[j], st.z[i] - st.z[j]});
    const Vec3 move = Vec3{p.x[i] - st.x[i], p.y[i] - st.y[i], p.z[i] - st.z[i]} -
                      Vec3{p.x[j] - st.x[j], p.y[j] - st.y[j], p.z[j] - st.z[j]};
    const Vec3 d1 = d0 + move;
    const PeriodicState &si = *state_of_[i], &sj = *state_of_[j];
    const double contact = p.radius[i] + p.radius[j];
    const double swing = relative_swing(si, sj) + path_max_[i] + path_max_[j];
    // Next step: the relative drift may close at most gap_fraction of the surface gap.
    const double drift = norm(move) / periods_;  // per period [m]
    const double gap = norm(d1) - contact - swing;
    if (drift > 0.0) out.allowed = std::min(out.allowed, params_.gap_fraction * std::max(gap, 0.0) / drift);
    // Within their swing both are evaluated at the next step, unless they are a close pair: its
    // part of their effects is evaluated at every step anyway, and a change of their close pairs
    // makes both active (effect_spans.hpp).
    if (gap <= 0.0 && spans_.enabled() && !close_.holds(i, j)) out.capped.push_back({i, j});
    if (!swept_contact(d0, d1, contact + swing)) return;
    // Fine search along the step: mean drift (straight) plus the relative oscillation, sample by
    // sample (g = 1 .. periods x samples).
    auto at = [&](int g) {
      const int m = (g - 1) / samples, k = (g - 1) % samples + 1;
      const double tau = period * k / samples;
      double xi, zi, xj, zj;
      if (const double* t = sample_table_of_[i]) { xi = t[2 * k]; zi = t[2 * k + 1]; }
      else si.displacement_at(cos_at[k], sin_at[k], xi, zi);
      if (const double* t = sample_table_of_[j]) { xj = t[2 * k]; zj = t[2 * k + 1]; }
      else sj.displacement_at(cos_at[k], sin_at[k], xj, zj);
      const double f = (m + static_cast<double>(k) / samples) / periods_;
      return d0 + f * move + Vec3{xi - xj, 0.0, zi - zj} + path_offset(i, tau / period) - path_offset(j, tau / period);
    };
    // The relative position moves at most `step` per sample: the drift, the oscillation's speed
    // bound, and the slopes of the two deviation paths (linear between their points, each within
    // path_max of its chord). From a sample at |cur| - contact = room, no point of the next L
    // segments is within contact while L step < room: they are skipped, and the first segment
    // that touches, the contact and its time, are those of the search without skipping.
    const double step = 1.01 * (norm(move) / (periods_ * samples) + relative_speed_bound(si, sj) * period / samples +
                                2.0 * (path_max_[i] * path_points(i) + path_max_[j] * path_points(j)) / samples);
    const int total = periods_ * samples;
    Vec3 prev = d0;
    for (int g = 1; g <= total; ++g) {
      const Vec3 cur = at(g);
      if (swept_contact(prev, cur, contact)) {
        const int m = (g - 1) / samples, k = (g - 1) % samples + 1;
        out.touching.push_back({std::min(i, j), std::max(i, j)});
        out.first = std::min(out.first, t_start + m * period + period * k / samples);
        return;
      }
      prev = cur;
      const double room = norm(cur) - contact;
      if (!(step > 0.0) || room <= 2.0 * step) continue;
      const double free = std::ceil(room / step) - 1.0;  // segments that cannot touch
      if (free >= total - g) return;                        // none of the rest can
      g += static_cast<int>(free);
      prev = at(g);
    }
  };
  std::vector<Found> found(1, none);
  if (const auto* candidates = sim.contact_candidates(); candidates && candidates->size() >= kParallelThreshold) {
    found.assign(static_cast<std::size_t>(omp_get_max_threads()), none);
#pragma omp parallel
    {
      Found& mine = found[static_cast<std::size_t>(omp_get_thread_num())];
#pragma omp for schedule(dynamic, 64)
      for (std::size_t k = 0; k < candidates->size(); ++k) test((*candidates)[k].i, (*candidates)[k].j, mine);
    }
  } else if (candidates) {
    for (const ContactPair& c : *candidates) test(c.i, c.j, found[0]);
  } else {
    for (std::uint32_t i = 0; i < n; ++i)
      for (std::uint32_t j = i + 1; j < n; ++j) test(i, j, found[0]);
  }
  double allowed = none.allowed, first = none.first;
  std::vector<ContactPair> touching, capped;
  for (const Found& f : found) {
    allowed = std::min(allowed, f.allowed);
    first = std::min(first, f.first);
    touching.insert(touching.end(), f.touching.begin(), f.touching.end());
    capped.insert(capped.end(), f.capped.begin(), f.capped.end());
  }
  if (WorkShare* share = sim.work_share()) {  // each rank searched the candidates of its rows (MPI)
    allowed = share->min(allowed);
    first = share->min(first);
    // A pair's partner may be another rank's particle: every rank caps both of every pair (a cap
    // to zero periods is the same in any order and any number of times).
    if (spans_.enabled()) share->share_pairs(capped);
  }
  for (const ContactPair& c : capped) {
    spans_.cap(c.i, 0.0);
    spans_.cap(c.j, 0.0);
  }
  next_periods_ = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(allowed)), 1, params_.max_periods);
  if (params_.max_step_drift_m > 0.0 && n > 0) {
    // Each particle's drift relative to the mean stays within the Verlet list's step allowance.
    double mx = 0.0, my = 0.0, mz = 0.0;
    for (std::size_t i = 0; i < n; ++i) { mx += p.x[i] - st.x[i]; my += p.y[i] - st.y[i]; mz += p.z[i] - st.z[i]; }
    mx /= n; my /= n; mz /= n;
    double worst = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      const double dx = p.x[i] - st.x[i] - mx, dy = p.y[i] - st.y[i] - my, dz = p.z[i] - st.z[i] - mz;
      worst = std::max(worst, std::sqrt(dx * dx + dy * dy + dz * dz));  // (not std::hypot: slow, and no overflow here)
    }
    const double per_period = worst / periods_;
    if (per_period > 0.0)
      next_periods_ = std::clamp<std::int64_t>(
          std::min<std::int64_t>(next_periods_, static_cast<std::int64_t>(params_.max_step_drift_m / per_period)), 1,
          params_.max_periods);
  }
  if (spans_.enabled()) {
    share_spans(sim);  // under MPI: the owners' spans, on every rank
    spans_.keep(p);
  }
  std::sort(touching.begin(), touching.end(),
            [](const ContactPair& a, const ContactPair& b) { return a.i != b.i ? a.i < b.i : a.j < b.j; });
  touching.erase(std::unique(touching.begin(), touching.end()), touching.end());
  *first_contact_s = first == std::numeric_limits<double>::max() ? sim.time() : first;
  return touching;
}

}  // namespace sonodem
