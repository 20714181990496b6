#include "core/integrator.hpp"

#include <cmath>

namespace sonodem {

void Rates::resize(std::size_t n) {
  for (auto* v : {&ux, &uy, &uz, &beta, &ax, &ay, &az}) v->assign(n, 0.0);
}

// MODEL.md 7, "exponential": exact solution over dt [s] of dv/dt = beta (u* - v) + a_ext.
void exponential_step(Particles& p, const Rates& r, double dt, double frame_dx) {
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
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

// MODEL.md 7, "verlet": v += h a(x, v), a = beta (u* - v) + a_ext [m/s^2], h [s].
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

}  // namespace sonodem
