// The close pairs of the period-averaged integrator (docs/averaged.md 2, "Close pairs";
// close_pairs.hpp): their selection at each step and their evaluation at the sub-points.
#include "core/averaged_integrator.hpp"
#include "core/averaged_phase.hpp"
#include "core/simulation.hpp"

namespace sonodem {

using averaged::kPerPhase;
using averaged::phase_time;
using averaged::tabulate;

const double* AveragedIntegrator::fine_table(const PeriodicState& s, double period) {
  auto [it, fresh] = fine_tables_.try_emplace(&s);
  if (fresh) tabulate(s, period, static_cast<std::size_t>(params_.phase_points * params_.close_pairs.points), it->second);
  return it->second.data();
}

void AveragedIntegrator::select_close_pairs(Simulation& sim) {
  const Particles& p = sim.particles();
  const std::size_t n = p.size();
  close_.select(p, sim.neighbour_list(), amplitude_, params_.phase_points, params_.close_pairs);
  if (WorkShare* share = sim.work_share()) {  // the members of the other ranks' rows (MPI)
    EffectSums flags;
    flags.reset(n);
    for (const std::uint32_t i : close_.members()) flags.wx[i] = 1.0;
    share->share_sums(flags);
    for (std::size_t i = 0; i < n; ++i)
      if (flags.wx[i] != 0.0) close_.set_member(i);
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
  const double period = sim.dt(), t0 = sim.time(), qf = ps.entrainment.frame_factor();
  const std::vector<std::uint32_t>& members = close_.members();
  auto evaluate = [&](double t_field, double u, EffectSums& out) { evaluate_effects(sim, close_.list(), t_field, u, out); };
  // The members at sub-point f (drift time drift_t [s], gas velocity u [m/s]).
  auto place_members = [&](std::size_t f, double drift_t, double u) {
    for (std::size_t m = 0; m < members.size(); ++m) {
      const std::uint32_t i = members[m];
      const PeriodicState& s = *state_of_[i];
      const double* tab = fine_table_of_[i] + 4 * f;
      // The deviation: the last pass's path at the sub-point, else the straight drift there, else
      // (the history's first pass, kept at the Q points only) its value at the phase point.
      double hd[6];
      if (fine_predicted_valid_) {
        const float* e = &fine_predicted_[(m * nf + f) * 6];
        std::copy(e, e + 6, hd);
      } else if (!on_predicted_path) {
        const double dv[3] = {dvx_[i], dvy_[i], dvz_[i]};
        for (int c = 0; c < 3; ++c) { hd[c] = dv[c] * drift_t; hd[3 + c] = dv[c]; }
      } else {
        std::copy(&held_[6 * m], &held_[6 * m] + 6, hd);
      }
      phase_.x[i] = p.x[i] + tab[2] + s.mean_x() * drift_t + hd[0];
      phase_.y[i] = p.y[i] + hd[1];
      phase_.z[i] = p.z[i] + tab[3] + s.mean_z() * drift_t + hd[2];
      phase_.vx[i] = tab[0] + hd[3]; phase_.vy[i] = hd[4]; phase_.vz[i] = tab[1] + hd[5];
      slip_x_[i] = (1.0 - qf) * u - phase_.vx[i];
      slip_y_[i] = -phase_.vy[i];
      slip_z_[i] = -phase_.vz[i];
    }
  };
  // The close pairs alone at the phase point, on the positions of at_q; for an odd K the middle
  // sub-point is the phase point itself, and its effects are at_q.
  EffectSums close_q, close_f;
  const double tq = phase_time(q, nq, period);
  evaluate(t0 + tq, ps.field.velocity(t0 + tq), close_q);
  const std::size_t shared = k_points % 2 == 1 ? k_points / 2 : k_points;
  for (std::size_t k = 0; k < k_points; ++k) {
    const std::size_t f = q * k_points + k;
    if (k != shared) {
      const double tf = phase_time(f, nf, period), u = ps.field.velocity(t0 + tf);
      place_members(f, tf + 0.5 * (periods - 1) * period, u);
      evaluate(t0 + tf, u, close_f);
    }
    const EffectSums& at_f = k == shared ? close_q : close_f;
    for (std::size_t m = 0; m < members.size(); ++m) {
      const std::uint32_t i = members[m];
      const double body = p.mass(i) * states_.body_acceleration(p.density[i]);
      float* r = &fine_[(m * nf + f) * kPerPhase];
      r[0] = static_cast<float>(at_q.wx[i] - close_q.wx[i] + at_f.wx[i]);
      r[1] = static_cast<float>(at_q.wy[i] - close_q.wy[i] + at_f.wy[i]);
      r[2] = static_cast<float>(at_q.wz[i] - close_q.wz[i] + at_f.wz[i]);
      r[3] = static_cast<float>(at_q.fx[i] - close_q.fx[i] + at_f.fx[i]);
      r[4] = static_cast<float>(at_q.fy[i] - close_q.fy[i] + at_f.fy[i]);
      r[5] = static_cast<float>(at_q.fz[i] - close_q.fz[i] + at_f.fz[i] - body);
    }
  }
}

}  // namespace sonodem
