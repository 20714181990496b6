// The close pairs of the period-averaged integrator (docs/averaged.md 2, "Close pairs";
// close_pairs.hpp): their selection at each step and their evaluation at the sub-points.
#include "core/averaged_integrator.hpp"
#include "core/averaged_phase.hpp"
#include "core/simulation.hpp"
#include "core/work_share.hpp"

namespace sonodem {

using averaged::kParallelThreshold;
using averaged::kPerPhase;
using averaged::phase_time;

const double* AveragedIntegrator::fine_table(const PeriodicState& s, double period) {
  auto [it, fresh] = fine_tables_.try_emplace(&s);
  if (fresh) {
    const std::size_t nq = static_cast<std::size_t>(params_.phase_points), k_points = static_cast<std::size_t>(fine_points());
    std::vector<double>& t = it->second;
    t.resize(4 * nq * stored_sub_points());
    for (std::size_t q = 0; q < nq; ++q) {
      for (std::size_t k = 0; k < k_points; ++k) {
        const std::int64_t slot = fine_slot(q, k);
        if (slot < 0) continue;
        const double tf = phase_time(q * k_points + k, nq * k_points, period);
        double* e = &t[4 * static_cast<std::size_t>(slot)];
        s.velocity(tf, e[0], e[1]);
        s.displacement(tf, e[2], e[3]);
      }
    }
  }
  return it->second.data();
}

void AveragedIntegrator::select_close_pairs(Simulation& sim) {
  const Particles& p = sim.particles();
  const std::size_t n = p.size();
  close_.select(p, sim.neighbour_list(), amplitude_, params_.phase_points, params_.close_pairs);
  if (WorkShare* share = sim.work_share(); owners_of(share, n)) {
    // The members of the other ranks' rows (MPI). Closeness is symmetric, so the owner of each
    // particle knows from its own row whether it is a member: one byte per particle is shared.
    std::vector<char> flags(n, 0);
    for (const std::uint32_t i : close_.members()) flags[i] = 1;
    const SharedColumn column{flags.data(), 1};
    share->share_blocks(std::span(&column, 1), share->owners());
    for (std::size_t i = 0; i < n; ++i)
      if (flags[i]) close_.set_member(i);
    close_.finish_members();
  }
  fine_table_of_.assign(n, nullptr);
  for (const std::uint32_t i : close_.members()) fine_table_of_[i] = fine_table(*state_of_[i], sim.dt());
}

// Close pairs (docs/averaged.md 2): at phase point q they are evaluated again alone, and at the K
// sub-points of its interval with their members at the lone positions and slips of the sub-point
// and on the deviation path of the last pass there; each member's effects at a sub-point are its
// full sums at q with the close pairs' part replaced by their value at the sub-point.
void AveragedIntegrator::evaluate_close(Simulation& sim, std::size_t q, int periods, bool on_predicted_path,
                                        const EffectSums& at_q) {
  const Particles& p = sim.particles();
  const PhysicsSet& ps = sim.physics();
  const std::size_t nq = static_cast<std::size_t>(params_.phase_points);
  const std::size_t k_points = static_cast<std::size_t>(fine_points()), nf = nq * k_points;
  const std::size_t ns = nq * stored_sub_points();  // stored sub-points per member
  const double period = sim.dt(), t0 = sim.time(), qf = ps.entrainment.frame_factor();
  const std::vector<std::uint32_t>& members = close_.members();
  auto evaluate = [&](double t_field, double u, EffectSums& out) {
    evaluate_effects(sim, close_.list(), &close_sources_, t_field, u, out);
  };
  // The members at sub-point k of interval q (drift time drift_t [s], gas velocity u [m/s]).
  auto place_members = [&](std::size_t q, std::size_t k, double drift_t, double u) {
    const std::size_t slot = static_cast<std::size_t>(fine_slot(q, k));
#pragma omp parallel for schedule(static) if (members.size() >= kParallelThreshold)
    for (std::size_t m = 0; m < members.size(); ++m) {
      if (!member_read_[m]) continue;  // another process's close rows read it
      const std::uint32_t i = members[m];
      const double* tab = fine_table_of_[i] + 4 * slot;
      // The deviation: the last pass's path at the sub-point, else the straight drift there, else
      // (the history's first pass, kept at the Q points only) its value at the phase point.
      double hd[6] = {};
      if (fine_holds_path_) {  // the path the last pass left in this slot of fine_
        const float* e = &fine_[(m * ns + slot) * 6];
        std::copy(e, e + 6, hd);
      } else if (!on_predicted_path) {
        const double dv[3] = {dvx_[i], dvy_[i], dvz_[i]};
        for (int c = 0; c < 3; ++c) { hd[c] = dv[c] * drift_t; hd[3 + c] = dv[c]; }
      } else {
        std::copy(&held_[6 * m], &held_[6 * m] + 6, hd);
      }
      phase_.x[i] = p.x[i] + tab[2] + mean_drift_[2 * i] * drift_t + hd[0];
      phase_.y[i] = p.y[i] + hd[1];
      phase_.z[i] = p.z[i] + tab[3] + mean_drift_[2 * i + 1] * drift_t + hd[2];
      phase_.vx[i] = tab[0] + hd[3]; phase_.vy[i] = hd[4]; phase_.vz[i] = tab[1] + hd[5];
      slip_x_[i] = (1.0 - qf) * u - phase_.vx[i];
      slip_y_[i] = -phase_.vy[i];
      slip_z_[i] = -phase_.vz[i];
    }
  };
  // The close pairs alone at the phase point, on the positions of at_q: each member's sums less
  // their part, to which each sub-point adds its own. (For an odd K the middle sub-point is the
  // phase point itself, whose effects are at_q, kept in per_phase_.)
  EffectSums& close = close_sums_;
  const double tq = phase_time(q, nq, period);
  evaluate(t0 + tq, ps.field.velocity(t0 + tq), close);
  close_base_.resize(6 * members.size() * nq);
#pragma omp parallel for schedule(static) if (members.size() >= kParallelThreshold)
  for (std::size_t m = 0; m < members.size(); ++m) {  // the owners' members (their rows)
    const std::uint32_t i = members[m];
    if (!mine(i)) continue;
    double* b = &close_base_[(m * nq + q) * 6];
    const double body = body_force_[i];
    if (!evaluated(i)) {  // its other pairs' part is the one it keeps (effect_spans.hpp), less the body forces
      float kept[kPerPhase];
      spans_.effects_now(i, q, kept);
      for (std::size_t c = 0; c < kPerPhase; ++c) b[c] = kept[c];
      b[5] += body;
      float* r = &per_phase_[(i * nq + q) * kPerPhase];  // its effects at the phase point
      r[0] = static_cast<float>(b[0] + close.wx[i]); r[1] = static_cast<float>(b[1] + close.wy[i]);
      r[2] = static_cast<float>(b[2] + close.wz[i]); r[3] = static_cast<float>(b[3] + close.fx[i]);
      r[4] = static_cast<float>(b[4] + close.fy[i]); r[5] = static_cast<float>(b[5] + close.fz[i] - body);
      continue;
    }
    b[0] = at_q.wx[i] - close.wx[i]; b[1] = at_q.wy[i] - close.wy[i]; b[2] = at_q.wz[i] - close.wz[i];
    b[3] = at_q.fx[i] - close.fx[i]; b[4] = at_q.fy[i] - close.fy[i]; b[5] = at_q.fz[i] - close.fz[i];
  }
  for (std::size_t k = 0; k < k_points; ++k) {
    const std::int64_t slot = fine_slot(q, k);
    if (slot < 0) continue;
    const std::size_t f = q * k_points + k;
    const double tf = phase_time(f, nf, period), u = ps.field.velocity(t0 + tf);
    place_members(q, k, tf + 0.5 * (periods - 1) * period, u);
    evaluate(t0 + tf, u, close);
#pragma omp parallel for schedule(static) if (members.size() >= kParallelThreshold)
    for (std::size_t m = 0; m < members.size(); ++m) {  // the others' slots still hold their paths
      const std::uint32_t i = members[m];
      if (!mine(i)) continue;
      const double* b = &close_base_[(m * nq + q) * 6];
      const double body = body_force_[i];  // in the lone state
      float* r = &fine_[(m * ns + static_cast<std::size_t>(slot)) * kPerPhase];
      r[0] = static_cast<float>(b[0] + close.wx[i]); r[1] = static_cast<float>(b[1] + close.wy[i]);
      r[2] = static_cast<float>(b[2] + close.wz[i]); r[3] = static_cast<float>(b[3] + close.fx[i]);
      r[4] = static_cast<float>(b[4] + close.fy[i]); r[5] = static_cast<float>(b[5] + close.fz[i] - body);
    }
  }
}

}  // namespace sonodem
