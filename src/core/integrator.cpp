#include "core/integrator.hpp"

#include <cmath>

#include "core/simulation.hpp"

namespace sonodem {

void Rates::resize(std::size_t n) {
  for (auto* v : {&ux, &uy, &uz, &beta, &ax, &ay, &az}) v->resize(n);
}

// docs/model.md 7, "exponential": exact solution over dt [s] of dv/dt = beta (u* - v) + a_ext.
void exponential_step(Particles& p, const Rates& r, double dt, double frame_dx, const std::vector<std::uint32_t>* only) {
  const std::size_t n = only ? only->size() : p.size();
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t i = only ? (*only)[k] : k;
    const double b = r.beta[i];
    const double one_minus_e = -std::expm1(-b * dt);  // 1 - exp(-beta dt), exact for small beta dt
    const double lag = one_minus_e / b;               // [s]
    // v_inf = u* + a_ext / beta; v(t+dt) = v_inf + (v - v_inf) e; x += v_inf dt + (v - v_inf) lag
    const double vix = r.ux[i] + r.ax[i] / b, viy = r.uy[i] + r.ay[i] / b, viz = r.uz[i] + r.az[i] / b;
    const double dvx = p.vx[i] - vix, dvy = p.vy[i] - viy, dvz = p.vz[i] - viz;
    p.x[i] += vix * dt + dvx * lag + frame_dx;
    p.y[i] += viy * dt + dvy * lag;
    p.z[i] += viz * dt + dvz * lag;
    p.vx[i] = vix + dvx * (1.0 - one_minus_e);
    p.vy[i] = viy + dvy * (1.0 - one_minus_e);
    p.vz[i] = viz + dvz * (1.0 - one_minus_e);
  }
}

// docs/model.md 7, "verlet": v += h a(x, v), a = beta (u* - v) + a_ext [m/s^2], h [s].
void verlet_kick(Particles& p, const Rates& r, double h) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] += h * (r.beta[i] * (r.ux[i] - p.vx[i]) + r.ax[i]);
    p.vy[i] += h * (r.beta[i] * (r.uy[i] - p.vy[i]) + r.ay[i]);
    p.vz[i] += h * (r.beta[i] * (r.uz[i] - p.vz[i]) + r.az[i]);
  }
}

void verlet_drift(Particles& p, double dt, double frame_dx) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.x[i] += dt * p.vx[i] + frame_dx;
    p.y[i] += dt * p.vy[i];
    p.z[i] += dt * p.vz[i];
  }
}

namespace {
double frame_displacement(const Simulation& sim, double t, double dt) {  // [m]
  const double q = sim.physics().entrainment.frame_factor();
  return q != 0.0 ? q * sim.physics().field.displacement(t, t + dt) : 0.0;
}

// Shared by the resolved schemes: contacts along the straight path of the step (docs/model.md 8).
class ResolvedIntegrator : public Integrator {
 public:
  std::vector<ContactPair> contacts(const Simulation& sim, double* first_contact_s) override {
    *first_contact_s = sim.time();  // the end of the step of first contact (docs/model.md 9)
    return find_swept_contacts(sim.step_start(), sim.particles(), sim.box(), sim.contact_candidates());
  }
};

class ExponentialIntegrator final : public ResolvedIntegrator {
 public:
  std::string_view name() const override { return "exponential"; }
  std::int64_t advance(Simulation& sim, std::int64_t) override {
    const double t = sim.time(), dt = sim.dt();
    sim.update_neighbours();  // may wrap and reorder the particles: before the start is captured
    sim.capture_step_start();
    const double frame_dx = frame_displacement(sim, t, dt);
    // Rates from the start-of-step state with u_ac at mid-step (docs/model.md section 7). Under
    // MPI each process advances its own particles, then the new states are shared.
    const Rates& rates = sim.evaluate_own_rates(t + 0.5 * dt);
    PhaseTimer timer(sim.mutable_phase_times(), PhaseTimes::integrate);
    exponential_step(sim.mutable_particles(), rates, dt, frame_dx, sim.owned());
    sim.share_states();
    return 1;
  }
};

class VerletIntegrator final : public ResolvedIntegrator {
 public:
  std::string_view name() const override { return "verlet"; }
  std::int64_t advance(Simulation& sim, std::int64_t) override {
    const double t = sim.time(), dt = sim.dt();
    sim.update_neighbours();
    sim.capture_step_start();
    const double frame_dx = frame_displacement(sim, t, dt);
    {
      const Rates& rates = sim.evaluate_rates(t);
      PhaseTimer timer(sim.mutable_phase_times(), PhaseTimes::integrate);
      verlet_kick(sim.mutable_particles(), rates, 0.5 * dt);
      verlet_drift(sim.mutable_particles(), dt, frame_dx);
    }
    const Rates& rates = sim.evaluate_rates(t + dt);
    PhaseTimer timer(sim.mutable_phase_times(), PhaseTimes::integrate);
    verlet_kick(sim.mutable_particles(), rates, 0.5 * dt);
    return 1;
  }
};
}  // namespace

std::unique_ptr<Integrator> make_resolved_integrator(IntegratorKind kind) {
  if (kind == IntegratorKind::verlet) return std::make_unique<VerletIntegrator>();
  return std::make_unique<ExponentialIntegrator>();
}

}  // namespace sonodem
