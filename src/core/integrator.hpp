#pragma once
// Time integrators (MODEL.md section 7). Both work on the integrated velocity v_int and on
// per-particle rates frozen at one evaluation: dv_int/dt = beta (u* - v_int) + a_ext, with
// u* the gas velocity the particle relaxes toward, beta = C/m the drag rate and a_ext the
// acceleration from all non-drag forces.
#include <vector>

#include "core/particles.hpp"

namespace sonodem {

enum class IntegratorKind { exponential, verlet };

struct Rates {
  std::vector<double> ux, uy, uz;  // u* [m/s]
  std::vector<double> beta;        // C/m [1/s]
  std::vector<double> ax, ay, az;  // a_ext [m/s^2]
  void resize(std::size_t n);
};

// Exact integration over dt with frozen rates ("exponential" scheme); frame_dx [m] is the
// displacement of the imposed oscillation over the step (zero in dynamic entrainment).
void exponential_step(Particles& p, const Rates& r, double dt, double frame_dx);

// Velocity Verlet parts: v += h a(x, v) and x += dt v + frame_dx.
void verlet_kick(Particles& p, const Rates& r, double h);
void verlet_drift(Particles& p, double dt, double frame_dx);

// Largest stable velocity-Verlet step for relaxation time tau_min: dt < 2 tau_min (MODEL.md 7).
inline double verlet_max_dt(double tau_min_s) { return 2.0 * tau_min_s; }

}  // namespace sonodem
