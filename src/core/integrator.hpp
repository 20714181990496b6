#pragma once
// Time integrators (docs/model.md section 7). Every scheme is a type behind the Integrator interface,
// chosen once when the simulation is set up; Simulation::step only calls it.
//
// The resolved schemes work on the integrated velocity v_int and on per-particle rates frozen at
// one evaluation: dv_int/dt = beta (u* - v_int) + a_ext, with u* the gas velocity the particle
// relaxes toward, beta = C/m the drag rate and a_ext the acceleration from all non-drag forces.
#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/contact.hpp"
#include "core/particles.hpp"

namespace sonodem {

class Simulation;

enum class IntegratorKind { exponential, verlet };

class Integrator {
 public:
  virtual ~Integrator() = default;
  virtual std::string_view name() const = 0;
  // Advances the particles by one step of at most max_ticks ticks (one tick = Simulation::dt());
  // returns the ticks the step covered. The simulation adds them to its step counter.
  virtual std::int64_t advance(Simulation& sim, std::int64_t max_ticks) = 0;
  // Pairs that touched during the last advance, sorted by (i, j), and the time of the first
  // contact [s] in *first_contact_s.
  virtual std::vector<ContactPair> contacts(const Simulation& sim, double* first_contact_s) = 0;
  // The integrator's own state, for checkpoints (nothing for the resolved schemes); load runs
  // after the rest of the simulation is restored.
  virtual void save(std::ostream&, const Simulation&) const {}
  virtual void load(std::istream&, Simulation&) {}
  // What the last step's cost depended on, one line for the end-of-run table ("": nothing to say).
  virtual std::string end_summary() const { return {}; }
};

// "exponential" and "verlet": every acoustic period resolved in steps of dt.
std::unique_ptr<Integrator> make_resolved_integrator(IntegratorKind kind);

struct Rates {
  std::vector<double> ux, uy, uz;  // u* [m/s]
  std::vector<double> beta;        // C/m [1/s]
  std::vector<double> ax, ay, az;  // a_ext [m/s^2]
  void resize(std::size_t n);  // values unset: an evaluation writes every one
};

// Exact integration over dt with frozen rates ("exponential" scheme); frame_dx [m] is the
// displacement of the imposed oscillation over the step (zero in dynamic entrainment). `only`:
// the particles to advance (null: all).
void exponential_step(Particles& p, const Rates& r, double dt, double frame_dx,
                      const std::vector<std::uint32_t>* only = nullptr);

// Velocity Verlet parts: v += h a(x, v) and x += dt v + frame_dx.
void verlet_kick(Particles& p, const Rates& r, double h);
void verlet_drift(Particles& p, double dt, double frame_dx);

// Largest stable velocity-Verlet step for relaxation time tau_min: dt < 2 tau_min (docs/model.md 7).
inline double verlet_max_dt(double tau_min_s) { return 2.0 * tau_min_s; }

}  // namespace sonodem
