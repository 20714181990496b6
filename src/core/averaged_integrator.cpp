#include "core/averaged_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/averaged_phase.hpp"
#include "core/fast_expm1.hpp"
#include "core/serialize.hpp"
#include "core/simulation.hpp"
#include "core/work_share.hpp"

namespace sonodem {

using averaged::kParallelThreshold;
using averaged::kPerPhase;
using averaged::phase_time;
using averaged::tabulate;

namespace {
// The integrator's block in a checkpoint; AVG-02 adds the path history (AVG-01 still loads).
// AVG-03 the effect spans (effect_spans.hpp).
constexpr char kStateTag[8] = "AVG-03";
constexpr char kStateTagV2[8] = "AVG-02";
constexpr char kStateTagV1[8] = "AVG-01";

// The lone particle at phase point tq: slip s0 (x, z), drag drive g0 = target u_ac - v_lone (x, z)
// [m/s], drag coefficient C0 [N s/m]; slip_u = (1 - q_f) u_ac and drive_u = target u_ac [m/s] come
// rounded (as when the step stored these per phase point: no fused multiply-add here).
struct Lone {
  double s0x, s0z, g0x, g0z, c0;
};
// v: the lone velocity (x, z) there [m/s], from phase_table.
Lone lone_at(const double* v, double radius, double slip_u, double drive_u, const Drag& drag) {
  const double vx = v[0], vz = v[1];
  Lone l{slip_u - vx, -vz, drive_u - vx, -vz, 0.0};
  // Not std::hypot, whose care for overflow is slow, and this runs per particle and sub-step:
  // slips are far from the range where the squares over- or underflow.
  l.c0 = drag.coefficient(radius, std::sqrt(l.s0x * l.s0x + l.s0z * l.s0z));
  return l;
}

// The deviation's displacement and velocity at the midpoint of a sub-step of length h [s] that
// starts at displacement o [m] and deviation dv [m/s] and relaxes at rate b [1/s] toward vi
// (exactly, as the sub-step itself): e[0..2] += w (o + ...), e[3..5] += w dv(h / 2).
void add_midpoint(float* e, double w, const double o[3], const double dv[3], const double vi[3], double b, double h) {
  const double half = -expm1_nonpositive(-0.5 * b * h), half_lag = half / b;
  for (int k = 0; k < 3; ++k) {
    e[k] += w * (o[k] + vi[k] * 0.5 * h + (dv[k] - vi[k]) * half_lag);
    e[3 + k] += w * (vi[k] + (dv[k] - vi[k]) * (1.0 - half));
  }
}

// The path at a phase point: the midpoint of the sub-step (add_midpoint) or, with `midpoint`
// false, its start (o, dv themselves).
void record_path(float* e, double w, const double o[3], const double dv[3], const double vi[3], double b, double h,
                 bool midpoint) {
  if (midpoint) return add_midpoint(e, w, o, dv, vi, b, h);
  for (int k = 0; k < 3; ++k) {
    e[k] += w * o[k];
    e[3 + k] += w * dv[k];
  }
}

// Coasting needs the history predictor: a coasting particle is placed on the path its slot of
// per_phase_ holds, and only the history predictor keeps one there.
SpanParams coasting_with(const AveragedParams& p) {
  SpanParams s = p.spans;
  s.coast = s.coast && p.predictor == Predictor::history;
  return s;
}

}  // namespace

AveragedIntegrator::AveragedIntegrator(const AveragedParams& params, const PhysicsSet& physics)
    : params_(params),
      states_(physics, 12, params.state_class_width),
      spans_(coasting_with(params), static_cast<std::size_t>(params.phase_points)) {}

const double* AveragedIntegrator::phase_table(const PeriodicState& s, double period) {
  auto [it, fresh] = tables_.try_emplace(&s);
  if (fresh) tabulate(s, period, static_cast<std::size_t>(params_.phase_points), it->second);
  return it->second.data();
}

void AveragedIntegrator::look_up_states(const Particles& p, double period) {
  const std::size_t n = p.size(), nq = static_cast<std::size_t>(params_.phase_points);
  state_of_.resize(n);
  table_of_.resize(n);
  sample_table_of_.resize(n);
  mean_drift_.resize(2 * n);
  body_force_.resize(n);
  dvx_.resize(n); dvy_.resize(n); dvz_.resize(n);
  amplitude_.resize(4 * n);
  // A state depends on the radius and density alone: a particle whose index still holds the same
  // pair keeps its state (merges and rebuilds renumber only some; the table lookups cost 2 % of a
  // step at 10^5 particles).
  const std::size_t known = std::min(n, looked_up_.size() / 2);
  looked_up_.resize(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    if (i >= known || looked_up_[2 * i] != p.radius[i] || looked_up_[2 * i + 1] != p.density[i]) {
      const PeriodicState& s = states_.get(p.radius[i], p.density[i]);
      state_of_[i] = &s;
      table_of_[i] = phase_table(s, period);
      sample_table_of_[i] = sample_table(s, period);
      mean_drift_[2 * i] = s.mean_x();
      mean_drift_[2 * i + 1] = s.mean_z();
      body_force_[i] = p.mass(i) * states_.body_acceleration(p.density[i]);
      // First harmonic of the displacement, (a cos + b sin) / omega integrated: (b, -a) / omega [m].
      double* a = &amplitude_[4 * i];
      const bool harmonic = s.cx.size() >= 3 && s.cz.size() >= 3 && s.omega > 0.0;
      a[0] = harmonic ? (s.cx[2] + s.lab_shift_b1) / s.omega : 0.0;
      a[1] = harmonic ? -(s.cx[1] + s.lab_shift_a1) / s.omega : 0.0;
      a[2] = harmonic ? s.cz[2] / s.omega : 0.0;
      a[3] = harmonic ? -s.cz[1] / s.omega : 0.0;
      looked_up_[2 * i] = p.radius[i];
      looked_up_[2 * i + 1] = p.density[i];
    }
    const double* start = table_of_[i] + 4 * nq;  // the lone state at the start of a period
    dvx_[i] = p.vx[i] - start[0]; dvy_[i] = p.vy[i]; dvz_[i] = p.vz[i] - start[1];
  }
}

// Every effect on the pairs of `list`, the particles at phase_ with the slips at the field time
// t_field [s] (u [m/s]), reading the source terms of `sources` only (null: all); counted. Under
// MPI only the own rows are evaluated, and only their sums are read.
void AveragedIntegrator::evaluate_effects(Simulation& sim, const NeighbourList& list,
                                          const std::vector<std::uint32_t>* sources, double t_field, double u,
                                          EffectSums& out, const std::vector<char>* rows) {
  const PhysicsSet& ps = sim.physics();
  out.reset(phase_.size());
  const EffectContext ctx{phase_, list, sim.box(), ps.gas, ps.drag, ps.field, t_field, u, slip_x_, slip_y_, slip_z_,
                          sources, rows};
  for (const auto& effect : ps.effects) effect->accumulate(ctx, out);
  // Under MPI each process reads only its own rows' sums (the owners integrate their particles);
  // the counts are summed over the processes once per step.
  own_evaluations_ += out.pair_evaluations;
}

// Every effect at Q phase points of the middle period of the step, at the oscillating positions
// and slips (docs/averaged.md 2): on the straight drift with the deviation of the step start
// (predictor) or on the path the last pass integrated (corrector).
void AveragedIntegrator::evaluate_phases(Simulation& sim, int periods, bool on_predicted_path, int pass) {
  PhaseTimer timer(sim.mutable_phase_times(), PhaseTimes::forces);
  const Particles& p = sim.particles();
  const PhysicsSet& ps = sim.physics();
  const std::size_t n = p.size(), nq = static_cast<std::size_t>(params_.phase_points);
  const double period = sim.dt(), t0 = sim.time();
  const double qf = ps.entrainment.frame_factor();
  phase_ = p;
  slip_x_.resize(n); slip_y_.resize(n); slip_z_.resize(n);
  per_phase_.resize(n * nq * kPerPhase);
  held_.resize(close_.members().size() * 6);
  fine_.resize(close_.members().size() * nq * stored_sub_points() * kPerPhase);
  EffectSums& sums = phase_sums_;
  for (std::size_t q = 0; q < nq; ++q) {
    const double tq = phase_time(q, nq, period);
    const double drift_t = tq + 0.5 * (periods - 1) * period;  // time of the middle period's phase point
    const double u = ps.field.velocity(t0 + tq);
    auto place = [&](std::size_t i) {
      const double* tab = table_of_[i] + 4 * q;
      const double vx = tab[0], vz = tab[1], xx = tab[2], xz = tab[3];
      double ox = dvx_[i] * drift_t, oy = dvy_[i] * drift_t, oz = dvz_[i] * drift_t;  // deviation's displacement
      double dvx = dvx_[i], dvy = dvy_[i], dvz = dvz_[i];
      if (on_predicted_path) {  // the path the last pass left in this slot
        const float* e = &per_phase_[(i * nq + q) * 6];
        ox = e[0]; oy = e[1]; oz = e[2];
        dvx = e[3]; dvy = e[4]; dvz = e[5];
      }
      phase_.x[i] = p.x[i] + xx + mean_drift_[2 * i] * drift_t + ox;
      phase_.y[i] = p.y[i] + oy;
      phase_.z[i] = p.z[i] + xz + mean_drift_[2 * i + 1] * drift_t + oz;
      phase_.vx[i] = vx + dvx; phase_.vy[i] = dvy; phase_.vz[i] = vz + dvz;
      slip_x_[i] = (1.0 - qf) * u - phase_.vx[i];
      slip_y_[i] = -phase_.vy[i];
      slip_z_[i] = -phase_.vz[i];
      if (const std::int64_t m = close_.slot(i); m >= 0) {  // its close pairs' sub-points hold this deviation
        double* hd = &held_[6 * static_cast<std::size_t>(m)];
        hd[0] = ox; hd[1] = oy; hd[2] = oz; hd[3] = dvx; hd[4] = dvy; hd[5] = dvz;
      }
    };
    // Under MPI only the particles the own rows read (the others' phase values are not used); in
    // a near-pair corrector pass only those of the near pairs and the close pairs.
    const bool near_pass = corrects_near_only() && pass > 0;
    const std::vector<std::uint32_t>* to_place = near_pass ? &near_placed_ : list_sources_;
    const std::size_t placed = to_place ? to_place->size() : n;
#pragma omp parallel for schedule(static) if (placed >= kParallelThreshold)
    for (std::size_t k = 0; k < placed; ++k) place(to_place ? (*to_place)[k] : k);
    const NeighbourList& list = spans_.enabled() ? spans_.active_list() : sim.neighbour_list();
    const std::vector<char>* rows = spans_.enabled() ? spans_.active_flags() : nullptr;
    if (near_pass) {  // the near pairs again, the far ones as at the first pass
      evaluate_effects(sim, near_rows_, &near_sources_, t0 + tq, u, sums);
      add_far(q, sums);
    } else {
      evaluate_effects(sim, list, list_sources_, t0 + tq, u, sums, rows);
      if (corrects_near_only()) {
        evaluate_effects(sim, near_rows_, &near_sources_, t0 + tq, u, near_sums_);
        hold_far(q, sums, near_sums_);
      }
    }
    if (close_.any()) evaluate_close(sim, q, periods, on_predicted_path, sums);
#pragma omp parallel for schedule(static) if (owned_.size() >= kParallelThreshold)
    for (std::size_t k = 0; k < owned_.size(); ++k) {  // the others' slots still hold their paths
      const std::uint32_t i = owned_[k];
      if (!evaluated(i)) continue;  // it integrates with the effects it keeps
      float* r = &per_phase_[(i * nq + q) * kPerPhase];
      // The body forces are in the lone state already: F is what the pair effects add.
      const double body = body_force_[i];
      r[0] = static_cast<float>(sums.wx[i]); r[1] = static_cast<float>(sums.wy[i]); r[2] = static_cast<float>(sums.wz[i]);
      r[3] = static_cast<float>(sums.fx[i]); r[4] = static_cast<float>(sums.fy[i]);
      r[5] = static_cast<float>(sums.fz[i] - body);
    }
  }
}

// The deviation over the step, exactly over each sub-step with frozen rates (docs/averaged.md 3).
void AveragedIntegrator::integrate(Simulation& sim, int periods, bool commit, bool all) {
  PhaseTimer timer(sim.mutable_phase_times(), PhaseTimes::integrate);
  Particles& p = sim.mutable_particles();
  const Drag& drag = sim.physics().drag;
  const std::size_t n = p.size(), nq = static_cast<std::size_t>(params_.phase_points);
  const double period = sim.dt(), h = period / static_cast<double>(nq);
  const PhysicsSet& ps = sim.physics();
  const double qf = ps.entrainment.frame_factor(), target = ps.entrainment.target_factor();
  std::vector<double> slip_u(nq), drive_u(nq);  // (1 - q_f) u_ac and target u_ac at the phase points [m/s]
  for (std::size_t q = 0; q < nq; ++q) {
    const double u = ps.field.velocity(sim.time() + phase_time(q, nq, period));
    slip_u[q] = (1.0 - qf) * u;
    drive_u[q] = target * u;
  }
  const bool keep = commit && keeps_history();
  const std::size_t k_points = static_cast<std::size_t>(fine_points());
  const std::size_t nf = nq * k_points, n_stored = nq * stored_sub_points();
  if (commit) {
    path_.assign(n * nq * 3, 0.0f);
    path_max_.assign(n, 0.0);
  } else {
    fine_holds_path_ = close_.any();
  }
  // The middle period of the step (the mean of the two middle ones for an even count), where the
  // corrector evaluates the effects.
  const int mid_lo = (periods - 1) / 2, mid_hi = periods / 2;
  const double mid_weight = mid_lo == mid_hi ? 1.0 : 0.5;
  // Members of close pairs are integrated over K sub-steps per interval with their sub-point
  // effects (evaluate_close); the path is still recorded at the Q phase points and interval ends.
  std::vector<double> fine_slip_u(k_points > 1 ? nf : 0), fine_drive_u(k_points > 1 ? nf : 0);
  for (std::size_t f = 0; k_points > 1 && f < nf; ++f) {
    const double u = ps.field.velocity(sim.time() + phase_time(f, nf, period));
    fine_slip_u[f] = (1.0 - qf) * u;
    fine_drive_u[f] = target * u;
  }
  // A particle's path, written to its slots of per_phase_ (and fine_) once it is integrated: they
  // hold its effects until then.
  const bool writes_path = !commit || keep;
  struct Scratch {
    std::vector<Lone> lone;
    std::vector<const float*> effects;  // per sub-step: the effects it integrates with
    std::vector<std::int64_t> slot;     // per sub-step of a member: its slot in fine_ (-1: the phase point's)
    std::vector<float> path, fine_path;
    std::vector<float> kept;            // an inactive particle's effects (effect_spans.hpp)
  };
  auto one = [&](std::size_t i, Scratch& scratch) {
    std::vector<Lone>& lone = scratch.lone;
    float* const own = scratch.path.data();  // as per_phase_: the path at the Q phase points
    // As fine_: the path at the stored sub-points; after the last pass the contact path (as path_,
    // at the K Q sub-step ends: 3 K Q <= 6 (K - 1) Q values for an odd K >= 3).
    float* const own_fine = scratch.fine_path.data();
    const std::int64_t member = close_.slot(i);
    std::fill(scratch.path.begin(), scratch.path.end(), 0.0f);
    if (member >= 0) std::fill(scratch.fine_path.begin(), scratch.fine_path.end(), 0.0f);
    const PeriodicState& s = *state_of_[i];
    const double radius = p.radius[i], inv_mass = 1.0 / p.mass(i);
    const double* tab = table_of_[i];
    const std::size_t sub = member >= 0 ? k_points : 1, ns = nq * sub;
    const double hs = h / static_cast<double>(sub);
    // The effects and the lone state at each sub-step, resolved once per particle (a member's
    // shared sub-points are its phase points).
    std::vector<const float*>& effects = scratch.effects;
    std::vector<std::int64_t>& slot = scratch.slot;
    if (member >= 0) {
      for (std::size_t f = 0; f < nf; ++f) {
        slot[f] = fine_slot(f / sub, f % sub);
        const std::size_t at = static_cast<std::size_t>(member) * n_stored + static_cast<std::size_t>(slot[f]);
        effects[f] = slot[f] >= 0 ? &fine_[at * kPerPhase] : &per_phase_[(i * nq + f / sub) * kPerPhase];
        const double* v = slot[f] >= 0 ? fine_table_of_[i] + 4 * slot[f] : tab + 4 * (f / sub);
        lone[f] = lone_at(v, radius, fine_slip_u[f], fine_drive_u[f], drag);
      }
    } else {
      const float* kept = nullptr;
      if (!evaluated(i)) {
        spans_.effects_now(i, scratch.kept.data());
        kept = scratch.kept.data();
      }
      for (std::size_t q = 0; q < nq; ++q) {
        effects[q] = kept ? kept + q * kPerPhase : &per_phase_[(i * nq + q) * kPerPhase];
        lone[q] = lone_at(tab + 4 * q, radius, slip_u[q], drive_u[q], drag);
      }
    }
    double dvx = dvx_[i], dvy = dvy_[i], dvz = dvz_[i], ox = 0.0, oy = 0.0, oz = 0.0;
    const int last = commit ? periods : mid_hi + 1;  // a prediction needs only the middle period
    double last_start[3] = {0.0, 0.0, 0.0};
    for (int m = 0; m < last; ++m) {
      const double px0 = ox, py0 = oy, pz0 = oz;  // displacement at the period start
      last_start[0] = px0; last_start[1] = py0; last_start[2] = pz0;
      for (std::size_t f = 0; f < ns; ++f) {
        const std::size_t q = f / sub, k = f % sub;
        const float* r = effects[f];
        const Lone& l = lone[f];
        const double sx = l.s0x + r[0] - dvx, sy = r[1] - dvy, sz = l.s0z + r[2] - dvz;
        const double c = drag.coefficient(radius, std::sqrt(sx * sx + sy * sy + sz * sz));
        const double b = c * inv_mass, ratio = 1.0 - l.c0 / c;  // beta [1/s]; Oseen part of the response
        // dv relaxes at rate beta toward w + (1 - C0/C) g0 + F/C (docs/averaged.md 3).
        const double vix = r[0] + ratio * l.g0x + r[3] / c, viy = r[1] + r[4] / c, viz = r[2] + ratio * l.g0z + r[5] / c;
        const double one_minus_e = -expm1_nonpositive(-b * hs), lag = one_minus_e / b;
        const double vi[3] = {vix, viy, viz}, dv[3] = {dvx, dvy, dvz};
        if (member >= 0 && !commit && (m == mid_lo || m == mid_hi) && slot[f] >= 0) {
          const double o[3] = {ox, oy, oz};
          add_midpoint(&own_fine[static_cast<std::size_t>(slot[f]) * 6], mid_weight, o, dv, vi, b, hs);
        }
        if (k == sub / 2) {
          // The path at the phase point (the interval's midpoint): the middle of this sub-step for
          // an odd count, its start for an even one.
          const double o[3] = {ox, oy, oz}, o_last[3] = {ox - px0, oy - py0, oz - pz0};
          if (!commit && (m == mid_lo || m == mid_hi)) {
            record_path(&own[q * 6], mid_weight, o, dv, vi, b, hs, sub % 2 == 1);
          } else if (keep && m == periods - 1) {  // the history predictor's path, from the last period's start
            record_path(&own[q * 6], 1.0, o_last, dv, vi, b, hs, sub % 2 == 1);
          }
        }
        ox += vix * hs + (dvx - vix) * lag; oy += viy * hs + (dvy - viy) * lag; oz += viz * hs + (dvz - viz) * lag;
        dvx = vix + (dvx - vix) * (1.0 - one_minus_e);
        dvy = viy + (dvy - viy) * (1.0 - one_minus_e);
        dvz = viz + (dvz - viz) * (1.0 - one_minus_e);
        if (commit && m == periods - 1) {
          float* e = member >= 0 ? &own_fine[f * 3] : &path_[(i * nq + q) * 3];
          e[0] = static_cast<float>(ox - px0); e[1] = static_cast<float>(oy - py0); e[2] = static_cast<float>(oz - pz0);
        }
      }
      if (commit && m == periods - 1) {
        const double cx = ox - px0, cy = oy - py0, cz = oz - pz0;  // the chord of the period
        float* path = member >= 0 ? own_fine : &path_[i * nq * 3];
        for (std::size_t f = 0; f < ns; ++f) {
          const double w = (f + 1.0) / static_cast<double>(ns);
          float* e = path + f * 3;
          const double ax = e[0] - cx * w, ay = e[1] - cy * w, az = e[2] - cz * w;
          e[0] = static_cast<float>(ax); e[1] = static_cast<float>(ay); e[2] = static_cast<float>(az);
          path_max_[i] = std::max(path_max_[i], std::sqrt(ax * ax + ay * ay + az * az));
        }
      }
    }
    if (writes_path) std::copy(own, own + nq * 6, &per_phase_[i * nq * 6]);
    if (member >= 0)  // its path at the sub-points, or after the last pass its contact path
      std::copy(own_fine, own_fine + n_stored * 6, &fine_[static_cast<std::size_t>(member) * n_stored * 6]);
    if (!commit) return;
    if (!chord_.empty()) {  // the deviation's displacement over the last period (effect_spans.hpp)
      chord_[3 * i] = ox - last_start[0]; chord_[3 * i + 1] = oy - last_start[1]; chord_[3 * i + 2] = oz - last_start[2];
    }
    const double vx0 = tab[4 * nq], vz0 = tab[4 * nq + 1];
    const double span = periods * period;  // [s]
    p.x[i] += s.mean_x() * span + ox; p.y[i] += oy; p.z[i] += s.mean_z() * span + oz;
    p.vx[i] = vx0 + dvx; p.vy[i] = dvy; p.vz[i] = vz0 + dvz;
  };
  auto scratch = [&] {
    return Scratch{std::vector<Lone>(nf), std::vector<const float*>(nf), std::vector<std::int64_t>(nf),
                   std::vector<float>(nq * 6), std::vector<float>(n_stored * 6), std::vector<float>(nq * kPerPhase)};
  };
  // With spans (effect_spans.hpp): a particle that coasts is not integrated at all; one that
  // keeps its effects gets its first prediction only, as another would give the path it has (a
  // close-pair member's slots of fine_ hold effects again, so it is predicted in every pass).
  const std::vector<std::uint32_t>& rows = !spans_.enabled() ? owned_ : all ? integrated_ : repredicted_;
  if (commit && spans_.enabled()) chord_.assign(3 * n, 0.0);
  const std::size_t n_rows = rows.size();
  if (n_rows >= kParallelThreshold) {
#pragma omp parallel
    {
      Scratch own = scratch();
#pragma omp for schedule(static)
      for (std::size_t k = 0; k < n_rows; ++k) one(rows[k], own);
    }
  } else {
    Scratch own = scratch();
    for (std::size_t k = 0; k < n_rows; ++k) one(rows[k], own);
  }
  if (commit && spans_.enabled()) coast_and_record(sim, periods);
  share_owned(sim, commit, writes_path);
  if (keep) history_.keep(p, per_phase_, nq * 6);
}

bool AveragedIntegrator::predict_from_history(const Particles& p, int periods, double period) {
  const std::size_t n = p.size(), nq = static_cast<std::size_t>(params_.phase_points);
  if (!keeps_history() || !history_.take(p, nq * 6, per_phase_, matched_)) return false;
  // The kept path is one period's; the step's middle period starts (periods - 1) / 2 periods on,
  // reached at the start deviation (the straight drift's estimate, as for the predictor).
  const double lead = 0.5 * (periods - 1) * period;  // [s]
  for (std::size_t i = 0; i < n; ++i) {
    const double dv[3] = {dvx_[i], dvy_[i], dvz_[i]};
    for (std::size_t q = 0; q < nq; ++q) {
      float* e = &per_phase_[(i * nq + q) * 6];
      if (matched_[i]) {
        for (int k = 0; k < 3; ++k) e[k] += static_cast<float>(dv[k] * lead);
      } else {  // merged since: the straight drift at the start deviation
        const double drift_t = phase_time(q, nq, period) + lead;
        for (int k = 0; k < 3; ++k) {
          e[k] = static_cast<float>(dv[k] * drift_t);
          e[3 + k] = static_cast<float>(dv[k]);
        }
      }
    }
  }
  return true;
}

std::int64_t AveragedIntegrator::advance(Simulation& sim, std::int64_t max_ticks) {
  const int periods = static_cast<int>(std::clamp<std::int64_t>(std::min(next_periods_, max_ticks), 1, params_.max_periods));
  // The list is checked at whole periods; the relative oscillation can carry pairs farther.
  look_up_states(sim.particles(), sim.dt());
  // Two bounds of a pair's relative oscillation, the sum of the two largest excursions about the
  // gas path or about half of it (periodic_state.hpp): the smaller one.
  double top[2][2] = {{0.0, 0.0}, {0.0, 0.0}};
  for (const PeriodicState* s : state_of_) {
    for (int b = 0; b < 2; ++b) {
      const double e = b == 0 ? s->excursion : s->half_gas_excursion;
      if (e > top[b][0]) { top[b][1] = top[b][0]; top[b][0] = e; } else if (e > top[b][1]) { top[b][1] = e; }
    }
  }
  sim.neighbour_strategy().set_motion_margin(std::min(top[0][0] + top[0][1], top[1][0] + top[1][1]));
  sim.neighbour_strategy().set_oscillation_bounds([this](double radius_m, double density) {
    const PeriodicState& s = states_.get(radius_m, density);
    return std::pair{s.excursion, s.half_gas_excursion};
  });
  const std::int64_t builds = sim.counters().neighbour_builds;
  sim.update_neighbours();  // a build reorders the particles
  if (sim.counters().neighbour_builds != builds) look_up_states(sim.particles(), sim.dt());
  select_close_pairs(sim);
  find_owned(sim);
  if (spans_.enabled()) begin_spans(sim, periods);
  fine_holds_path_ = false;
  sim.capture_step_start();
  if (corrects_near_only()) find_near_pairs(sim);
  evaluate_phases(sim, periods, predict_from_history(sim.particles(), periods, sim.dt()), 0);
  for (int k = 0; k < params_.corrections; ++k) {
    integrate(sim, periods, false, k == 0);  // predict the path
    evaluate_phases(sim, periods, true, k + 1);
  }
  if (spans_.enabled()) keep_effects(sim);
  integrate(sim, periods, true, true);
  WorkShare* share = sim.work_share();
  sim.mutable_counters().pair_evaluations += share ? share->sum(own_evaluations_) : own_evaluations_;
  own_evaluations_ = 0;
  periods_ = periods;
  ++steps_;
  return periods;
}

void AveragedIntegrator::save(std::ostream& out, const Simulation& sim) const {
  out.write(kStateTag, sizeof kStateTag);
  write_value(out, next_periods_);
  write_value(out, steps_);
  write_value(out, sim.neighbour_strategy().built_margin());
  history_.save(out);
  spans_.save(out);
}

void AveragedIntegrator::load(std::istream& in, Simulation& sim) {
  char tag[sizeof kStateTag];
  if (!in.read(tag, sizeof tag)) throw std::runtime_error("checkpoint: the averaged integrator's state is missing");
  const bool v3 = std::equal(tag, tag + sizeof tag, kStateTag);
  const bool v2 = v3 || std::equal(tag, tag + sizeof tag, kStateTagV2);
  if (!v2 && !std::equal(tag, tag + sizeof tag, kStateTagV1))
    throw std::runtime_error("checkpoint: the averaged integrator's state is missing");
  read_value(in, next_periods_);
  read_value(in, steps_);
  double margin = 0.0;
  read_value(in, margin);
  sim.neighbour_strategy().restore_built_margin(margin);
  history_ = PathHistory{};
  if (v2) history_.load(in);  // AVG-01 (no history): the next step predicts on the straight drift
  spans_ = EffectSpans(coasting_with(params_), static_cast<std::size_t>(params_.phase_points));
  if (v3) spans_.load(in);  // before AVG-03: every particle is evaluated at the next step
}

}  // namespace sonodem
