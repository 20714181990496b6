#include "cases/pair.hpp"

#include <cmath>

#include "cases/setup.hpp"

namespace sonodem {

Simulation make_pair_simulation(const CaseDef& def) {
  PhysicsSet physics = make_physics(def, def.wake.cutoff);
  const auto& p = def.pair;
  const double theta = p.angle * kPi / 180.0;
  Particles parts;
  parts.reserve(2);
  parts.push_back({}, initial_velocity(physics, p.radius_1, p.density_1), p.radius_1, p.density_1, 0);
  parts.push_back(p.separation * Vec3{std::cos(theta), 0.0, std::sin(theta)},
                  initial_velocity(physics, p.radius_2, p.density_2), p.radius_2, p.density_2, 1);
  auto integrator = make_integrator(def, physics);
  return Simulation(std::move(parts), Box::open(), std::move(physics), std::move(integrator), time_step(def));
}

namespace {
TrajectorySample sample_of(const Simulation& sim) {
  const Particles& p = sim.particles();
  TrajectorySample s{sim.time(), p.position(0), p.size() > 1 ? p.position(1) : p.position(0), 0.0, 0.0};
  const Vec3 d = s.x2 - s.x1;
  s.separation = norm(d);
  s.angle_deg = std::atan2(d.z, d.x) * 180.0 / kPi;
  return s;
}
}  // namespace

PairResult run_pair(const CaseDef& def, const std::function<void(const TrajectorySample&)>& sample) {
  Simulation sim = make_pair_simulation(def);
  const std::int64_t stride = def.output.trajectory_stride;
  if (sample) sample(sample_of(sim));
  sim.run_until(def.t_end(), [&](const Simulation& s) {
    const bool touched = s.counters().merges > 0;
    if (sample && !touched && (s.counters().steps % stride == 0)) sample(sample_of(s));
    return touched;
  });
  PairResult r;
  r.steps = sim.counters().steps;
  r.agglomerated = sim.counters().merges > 0;
  if (r.agglomerated) r.t_agg_s = sim.last_contact_time();
  else r.final_separation_m = norm(sim.particles().position(1) - sim.particles().position(0));
  if (sample && !r.agglomerated && r.steps % stride != 0) sample(sample_of(sim));
  return r;
}

}  // namespace sonodem
