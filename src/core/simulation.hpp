#pragma once
// The simulation loop (MODEL.md sections 3, 7 and 8), shared by every scenario: evaluate the
// effects, integrate one step, detect contacts along the step, merge, notify observers.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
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

struct SimulationCounters {
  std::int64_t steps = 0;
  std::int64_t merges = 0;            // merge events (one per cluster)
  std::int64_t neighbour_builds = 0;
  std::uint64_t pair_evaluations = 0; // effect pair evaluations within the cutoff
};

class Simulation {
 public:
  Simulation(Particles particles, Box box, PhysicsSet physics, IntegratorKind integrator, double dt_s,
             std::unique_ptr<NeighbourStrategy> neighbours = nullptr);

  void step();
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
  // Rates of the last force evaluation (for diagnostics and tests).
  const Rates& rates() const { return rates_; }
  // Evaluates the rates at the current state with the field at t_field_s, without stepping
  // (brings the neighbour list up to date first).
  void evaluate(double t_field_s);
  NeighbourStrategy& neighbour_strategy() { return *strategy_; }
  NeighbourList& mutable_neighbour_list() { return neighbours_; }
  // Shares rates and contacts with other processes (MPI runs); nullptr: a single process.
  void set_work_share(WorkShare* share) { share_ = share; }

 private:
  void update_neighbours();
  void evaluate_rates(double t_field_s);
  void resolve_contacts();

  Particles particles_;
  Box box_;
  PhysicsSet physics_;
  IntegratorKind integrator_;
  double dt_;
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
  StepStart start_;
};

}  // namespace sonodem
