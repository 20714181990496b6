#pragma once
// The simulation loop (docs/model.md sections 3, 7 and 8), shared by every scenario: evaluate the
// effects, integrate one step, detect contacts along the step, merge, notify observers.
#include <array>
#include <climits>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

#include "core/contact.hpp"
#include "core/integrator.hpp"
#include "core/neighbours.hpp"
#include "core/physics_set.hpp"
#include "core/work_share.hpp"

namespace sonodem {

class Simulation;

// Keeps the neighbour list fit for the current positions. The strategy may wrap positions into
// the box when it rebuilds (shifts in the list refer to the positions it was built with).
class NeighbourStrategy {
 public:
  virtual ~NeighbourStrategy() = default;
  // Called before every force evaluation; returns true when it rebuilt the list.
  virtual bool update(Particles& p, const Box& box, NeighbourList& list) = 0;
  // Called after merges, with the renumbering of the particles.
  virtual void after_merge(Particles& p, const Box& box, NeighbourList& list, const MergeMap& map) = 0;
  // Pairs that may touch before the next rebuild, or nullptr for a search of all close pairs.
  virtual const std::vector<ContactPair>* contact_candidates() const { return nullptr; }
  // Motion between the checks that the positions do not show [m] (the averaged integrator's
  // relative oscillation within a period); lists built with a skin keep room for it.
  virtual void set_motion_margin(double) {}
  // Per particle, from (radius [m], density [kg/m^3]): bounds of its oscillation about the gas path
  // and about half of it [m] (the averaged integrator's periodic states). With them a pair's
  // margin is its own, min(e_i + e_j, h_i + h_j), not the largest of any pair (issue 8: the list
  // then holds little more than the resolved one).
  using OscillationBounds = std::function<std::pair<double, double>(double radius_m, double density_kg_m3)>;
  virtual void set_oscillation_bounds(OscillationBounds) {}
  // The margin the current list was built with (checkpoints of the averaged integrator).
  virtual double built_margin() const { return 0.0; }
  virtual void restore_built_margin(double) {}
};

// Every pair, rebuilt when the particle count changes: for open boxes and few particles.
class AllPairsStrategy final : public NeighbourStrategy {
 public:
  bool update(Particles& p, const Box& box, NeighbourList& list) override;
  void after_merge(Particles& p, const Box& box, NeighbourList& list, const MergeMap&) override;
};

class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_step(const Simulation&) {}
  virtual void on_merges(const Simulation&, const std::vector<MergeEvent>&) {}
};

// Wall time spent per phase [s], read like LAMMPS's closing timing table.
struct PhaseTimes {
  enum Phase { neighbours, forces, integrate, contacts, observers, count };
  std::array<double, count> seconds{};
  bool enabled = false;  // off by default: see PhaseTimer
  static const char* name(int phase);
};

// Adds the wall time of a scope to one phase; does nothing when timing is off (reading the clock
// costs about as much as a whole two-particle step on some virtual machines).
class PhaseTimer {
 public:
  PhaseTimer(PhaseTimes& t, int phase) : t_(t), phase_(phase) {
    if (t_.enabled) start_ = std::chrono::steady_clock::now();
  }
  ~PhaseTimer() {
    if (t_.enabled)
      t_.seconds[phase_] += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  PhaseTimes& t_;
  int phase_;
  std::chrono::steady_clock::time_point start_;
};

struct SimulationCounters {
  std::int64_t steps = 0;             // ticks of dt (one per step for the resolved schemes)
  std::int64_t merges = 0;            // merge events (one per cluster)
  std::int64_t neighbour_builds = 0;
  std::uint64_t pair_evaluations = 0; // effect pair evaluations within the cutoff
};

class Simulation {
 public:
  // dt_s: one tick of the clock: the step of the resolved schemes, the period of the averaged one.
  Simulation(Particles particles, Box box, PhysicsSet physics, std::unique_ptr<Integrator> integrator, double dt_s,
             std::unique_ptr<NeighbourStrategy> neighbours = nullptr);
  Simulation(Particles particles, Box box, PhysicsSet physics, IntegratorKind integrator, double dt_s,
             std::unique_ptr<NeighbourStrategy> neighbours = nullptr)
      : Simulation(std::move(particles), box, std::move(physics), make_resolved_integrator(integrator), dt_s,
                   std::move(neighbours)) {}

  void step();
  // Steps never pass this many ticks (the end of the run); run_until sets it.
  void set_tick_limit(std::int64_t ticks) { tick_limit_ = ticks; }
  // Ticks covered by the last step (1 for the resolved schemes).
  std::int64_t last_step_ticks() const { return last_ticks_; }
  // Time of the first contact of the last step that had one [s] (the end of that step for the
  // resolved schemes); negative before any contact.
  double last_contact_time() const { return contact_time_; }
  // Steps until the time reaches t_end_s or stop(sim) returns true after a step.
  void run_until(double t_end_s, const std::function<bool(const Simulation&)>& stop = {});
  void add_observer(Observer* obs) { observers_.push_back(obs); }

  double time() const { return static_cast<double>(counters_.steps) * dt_; }  // [s]
  double dt() const { return dt_; }                                         // [s]
  const Particles& particles() const { return particles_; }
  Particles& mutable_particles() { return particles_; }
  const Box& box() const { return box_; }
  const PhysicsSet& physics() const { return physics_; }
  const NeighbourList& neighbour_list() const { return neighbours_; }
  const SimulationCounters& counters() const { return counters_; }
  SimulationCounters& mutable_counters() { return counters_; }
  const PhaseTimes& phase_times() const { return times_; }
  void enable_timing(bool on) { times_.enabled = on; }
  // Velocity of particle i in the laboratory frame [m/s] (adds the imposed oscillation).
  Vec3 lab_velocity(std::size_t i) const;
  // Rates of the last force evaluation (for diagnostics and tests; under MPI with the exponential
  // scheme only those of this process's particles).
  const Rates& rates() const { return rates_; }
  // Evaluates the rates at the current state with the field at t_field_s, without stepping
  // (brings the neighbour list up to date first).
  void evaluate(double t_field_s);
  NeighbourStrategy& neighbour_strategy() { return *strategy_; }
  const NeighbourStrategy& neighbour_strategy() const { return *strategy_; }
  NeighbourList& mutable_neighbour_list() { return neighbours_; }
  Integrator& integrator() { return *integrator_; }
  const Integrator& integrator() const { return *integrator_; }

  // --- for integrators --------------------------------------------------------------------
  void update_neighbours();
  void capture_step_start() { start_.capture(particles_); }
  const StepStart& step_start() const { return start_; }
  const std::vector<ContactPair>* contact_candidates() const { return strategy_->contact_candidates(); }
  // Rates at the current state with u_ac at t_field_s (the neighbour list must be current).
  const Rates& evaluate_rates(double t_field_s);
  // The same for this process's particles only (under MPI; all in one process): an integrator that
  // advances only them (owned()) then calls share_states.
  const Rates& evaluate_own_rates(double t_field_s);
  const std::vector<std::uint32_t>* owned();  // this process's particles; nullptr: all
  // The particles this process's rows of the list read (EffectContext::sources); nullptr: all.
  const std::vector<std::uint32_t>* own_rows_sources();
  void share_states();  // positions and velocities of every particle from its owner
  PhaseTimes& mutable_phase_times() { return times_; }
  // Shares rates and contacts with other processes (MPI runs); nullptr: a single process.
  void set_work_share(WorkShare* share) { share_ = share; }
  WorkShare* work_share() const { return share_; }

 private:
  void resolve_contacts();
  void compute_own_rates(double t_field_s);
  void refresh_partition();  // sources_ and owned_ for the current list

  Particles particles_;
  Box box_;
  PhysicsSet physics_;
  std::unique_ptr<Integrator> integrator_;
  double dt_;
  std::int64_t tick_limit_ = INT64_MAX;
  std::int64_t last_ticks_ = 0;
  double contact_time_ = -1.0;
  std::unique_ptr<NeighbourStrategy> strategy_;
  NeighbourList neighbours_;
  std::vector<Observer*> observers_;
  WorkShare* share_ = nullptr;
  SimulationCounters counters_;
  PhaseTimes times_;
  // Scratch reused every step (no allocation on the hot path).
  std::vector<double> slip_x_, slip_y_, slip_z_;
  EffectSums sums_;
  Rates rates_;
  // Under MPI: the particles the own rows read and this process's particles, for the list of
  // (neighbour builds, merges).
  std::vector<std::uint32_t> sources_, owned_;
  std::pair<std::int64_t, std::int64_t> partition_key_{-1, -1};
  StepStart start_;
};

}  // namespace sonodem
