#pragma once
// Shared fixtures: air, the paper's 8 um glass spheres, and small simulations built by hand.
#include "cases/setup.hpp"
#include "core/simulation.hpp"
#include "physics/body_forces.hpp"
#include "physics/wake.hpp"

namespace sonodem::test {

inline Gas air() { return Gas{}; }

// Physics with the given drag law and only the listed effects.
inline PhysicsSet bare_physics(double f_hz, double u0, DragLaw law = DragLaw::stokes) {
  PhysicsSet ps;
  ps.gas = air();
  ps.field = AcousticField(AcousticParams{f_hz, u0, WaveKind::travelling, 0.0}, ps.gas);
  ps.drag = Drag::make(law, ps.gas);
  return ps;
}

inline Simulation one_particle(PhysicsSet ps, double radius, double density, const Vec3& v0, IntegratorKind integ,
                               int steps_per_period) {
  Particles p;
  p.push_back({}, v0, radius, density, 0);
  const double dt = ps.field.period() / steps_per_period;
  return Simulation(std::move(p), Box::open(), std::move(ps), integ, dt);
}

}  // namespace sonodem::test
