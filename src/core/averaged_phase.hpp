#pragma once
// What the parts of the period-averaged integrator share (averaged_integrator.cpp, its close
// pairs and its contact search): the layout of the per-phase effects and the phase points.
#include <cstddef>
#include <vector>

#include "physics/periodic_state.hpp"

namespace sonodem::averaged {

// Per (particle, phase point): wake w (3) [m/s], pair force F (3) [N]. The lone particle's values
// there follow from its size alone and are recomputed (lone_at) rather than stored: 6 doubles per
// phase point instead of 11 (issue 8, memory).
constexpr std::size_t kPerPhase = 6;
// Loops over fewer particles than this stay on one thread: a parallel region costs microseconds.
constexpr std::size_t kParallelThreshold = 256;

inline double phase_time(std::size_t q, std::size_t nq, double period) {  // [s] after the period start
  return (static_cast<double>(q) + 0.5) * period / static_cast<double>(nq);
}

// A state's lone velocity and displacement (x, z) at nq phase points, then its velocity at the
// period start: 4 nq + 2 values.
inline void tabulate(const PeriodicState& s, double period, std::size_t nq, std::vector<double>& t) {
  t.resize(4 * nq + 2);
  for (std::size_t q = 0; q < nq; ++q) {
    const double tq = phase_time(q, nq, period);
    s.velocity(tq, t[4 * q], t[4 * q + 1]);
    s.displacement(tq, t[4 * q + 2], t[4 * q + 3]);
  }
  s.velocity(0.0, t[4 * nq], t[4 * nq + 1]);
}

}  // namespace sonodem::averaged
