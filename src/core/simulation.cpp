#include "core/simulation.hpp"

#include <climits>
#include <cmath>

namespace sonodem {


const char* PhaseTimes::name(int phase) {
  static const char* names[] = {"neighbours", "forces", "integrate", "contacts", "observers"};
  return names[phase];
}

void EffectSums::reset(std::size_t n) {
  for (auto* v : {&wx, &wy, &wz, &fx, &fy, &fz}) v->assign(n, 0.0);
  pair_evaluations = 0;
}

bool AllPairsStrategy::update(Particles& p, const Box&, NeighbourList& list) {
  if (list.particles() == p.size()) return false;
  list.build_all_pairs(p.size());
  return true;
}

void AllPairsStrategy::after_merge(Particles& p, const Box&, NeighbourList& list, const MergeMap&) {
  list.build_all_pairs(p.size());
}

Simulation::Simulation(Particles particles, Box box, PhysicsSet physics, std::unique_ptr<Integrator> integrator, double dt_s,
                       std::unique_ptr<NeighbourStrategy> neighbours)
    : particles_(std::move(particles)),
      box_(box),
      physics_(std::move(physics)),
      integrator_(std::move(integrator)),
      dt_(dt_s),
      strategy_(neighbours ? std::move(neighbours) : std::make_unique<AllPairsStrategy>()) {
  neighbours_.clear();
}

Vec3 Simulation::lab_velocity(std::size_t i) const {
  const double q = physics_.entrainment.frame_factor();
  return particles_.velocity(i) + Vec3{q * physics_.field.velocity(time()), 0.0, 0.0};
}

void Simulation::update_neighbours() {
  PhaseTimer timer(times_, PhaseTimes::neighbours);
  if (strategy_->update(particles_, box_, neighbours_)) ++counters_.neighbour_builds;
}

void Simulation::evaluate(double t_field) {
  update_neighbours();
  evaluate_rates(t_field);
}

void Simulation::refresh_partition() {
  if (partition_key_ == std::pair{counters_.neighbour_builds, counters_.merges}) return;
  neighbours_.sources(sources_);
  owned_particles(share_, particles_.size(), owned_);
  partition_key_ = {counters_.neighbour_builds, counters_.merges};
}

const std::vector<std::uint32_t>* Simulation::owned() {
  if (!owners_of(share_, particles_.size())) return nullptr;
  refresh_partition();
  return &owned_;
}

const std::vector<std::uint32_t>* Simulation::own_rows_sources() {
  if (!owners_of(share_, particles_.size())) return nullptr;
  refresh_partition();
  return &sources_;
}

void Simulation::compute_own_rates(double t_field) {
  Particles& p = particles_;
  const std::size_t n = p.size();
  const double u = physics_.field.velocity(t_field);  // u_ac along e_x [m/s]
  const double q = physics_.entrainment.frame_factor();
  slip_x_.resize(n); slip_y_.resize(n); slip_z_.resize(n);
  // Slip relative to the unperturbed field, (1 - q) u_ac - v_int (docs/model.md sections 4 and 5).
  for (std::size_t j = 0; j < n; ++j) {
    slip_x_[j] = (1.0 - q) * u - p.vx[j];
    slip_y_[j] = -p.vy[j];
    slip_z_[j] = -p.vz[j];
  }
  sums_.reset(n);
  // Under several processes, each computes its own particles' rates from its own rows, which read
  // the source terms of only some particles.
  const int* owner = owners_of(share_, n);
  const int me = share_ ? share_->rank() : 0;
  const EffectContext ctx{p, neighbours_, box_, physics_.gas, physics_.drag, physics_.field, t_field, u,
                          slip_x_, slip_y_, slip_z_, own_rows_sources()};
  for (const auto& effect : physics_.effects) effect->accumulate(ctx, sums_);

  rates_.resize(n);
  const double target = physics_.entrainment.target_factor();
  for (std::size_t i = 0; i < n; ++i) {
    if (owner && owner[i] != me) continue;
    const double sx = slip_x_[i] + sums_.wx[i], sy = slip_y_[i] + sums_.wy[i], sz = slip_z_[i] + sums_.wz[i];
    const double slip = std::sqrt(sx * sx + sy * sy + sz * sz);
    const double inv_mass = 1.0 / p.mass(i);
    rates_.beta[i] = physics_.drag.coefficient(p.radius[i], slip) * inv_mass;  // C/m [1/s]
    rates_.ux[i] = target * u + sums_.wx[i];
    rates_.uy[i] = sums_.wy[i];
    rates_.uz[i] = sums_.wz[i];
    rates_.ax[i] = sums_.fx[i] * inv_mass;
    rates_.ay[i] = sums_.fy[i] * inv_mass;
    rates_.az[i] = sums_.fz[i] * inv_mass;
  }
}

const Rates& Simulation::evaluate_rates(double t_field) {
  PhaseTimer timer(times_, PhaseTimes::forces);
  compute_own_rates(t_field);
  if (share_) share_->share_rates(rates_, sums_.pair_evaluations);
  counters_.pair_evaluations += sums_.pair_evaluations;
  return rates_;
}

const Rates& Simulation::evaluate_own_rates(double t_field) {
  PhaseTimer timer(times_, PhaseTimes::forces);
  compute_own_rates(t_field);
  counters_.pair_evaluations += share_ ? share_->sum(sums_.pair_evaluations) : sums_.pair_evaluations;
  return rates_;
}

void Simulation::share_states() {
  if (!owners_of(share_, particles_.size())) return;
  Particles& p = particles_;
  const SharedColumn columns[] = {{p.x.data(), 8}, {p.y.data(), 8}, {p.z.data(), 8},
                                  {p.vx.data(), 8}, {p.vy.data(), 8}, {p.vz.data(), 8}};
  share_->share_blocks(columns, share_->owners());
}

void Simulation::step() {
  last_ticks_ = integrator_->advance(*this, tick_limit_ - counters_.steps);
  counters_.steps += last_ticks_;
  resolve_contacts();
  PhaseTimer timer(times_, PhaseTimes::observers);
  for (Observer* obs : observers_) obs->on_step(*this);
}

void Simulation::resolve_contacts() {
  std::vector<MergeEvent> events;
  {
    PhaseTimer timer(times_, PhaseTimes::contacts);
    double first_contact = 0.0;
    auto pairs = integrator_->contacts(*this, &first_contact);  // first_contact: over every process
    if (share_) share_->share_pairs(pairs);
    if (!pairs.empty()) contact_time_ = first_contact;
    MergeMap map;
    // A merged sphere can overlap a third particle: repeat until no overlap is left (docs/model.md 8).
    while (!pairs.empty()) {
      auto merged = merge_clusters(particles_, box_, pairs, &map);
      strategy_->after_merge(particles_, box_, neighbours_, map);
      counters_.merges += static_cast<std::int64_t>(merged.size());
      for (auto& e : merged) events.push_back(std::move(e));
      pairs = find_overlaps(particles_, box_, strategy_->contact_candidates());
      if (share_) share_->share_pairs(pairs);
    }
  }
  if (events.empty()) return;
  PhaseTimer timer(times_, PhaseTimes::observers);
  for (Observer* obs : observers_) obs->on_merges(*this, events);
}

void Simulation::run_until(double t_end_s, const std::function<bool(const Simulation&)>& stop) {
  const auto total = static_cast<std::int64_t>(std::ceil(t_end_s / dt_ - 1e-9));
  set_tick_limit(total);
  while (counters_.steps < total) {
    step();
    if (stop && stop(*this)) break;
  }
}

}  // namespace sonodem
