#pragma once
// The periodic state of a lone particle in the acoustic field (docs/model.md sections 3, 4 and 9): the
// motion a particle settles into when nothing but the sound, the drag and the body forces act on
// it. The period-averaged integrator (docs/averaged.md) takes each particle's fast oscillation
// from here and integrates only the slow deviation from it.
//
// The integrated velocity over one period is kept as a Fourier series in t (t measured from a
// whole number of periods, omega = 2 pi f):
//   v_int(t) = c0 + sum_{h=1..H} (a_h cos(h omega t) + b_h sin(h omega t))     (x and z parts)
// Stokes drag: exact with H = 1 (v_x = A q sin(omega t + phi0 - atan(omega tau)), v_z = tau a_b).
// Oseen drag: the nonlinear periodic state, integrated from the Stokes state until it repeats
// (exactly for the sinusoidal forcing over each sub-step, the drag rate at the sub-step midpoint),
// then projected on H harmonics.
#include <cstdint>
#include <iosfwd>
#include <unordered_map>
#include <vector>

#include "core/physics_set.hpp"

namespace sonodem {

struct PeriodicState {
  // Fourier coefficients [m/s] of v_int, x and z (no y motion): c[0] = mean, then (a_h, b_h).
  std::vector<double> cx, cz;
  double lab_shift_a1 = 0.0, lab_shift_b1 = 0.0;  // q_p u_ac added to v_int_x for the lab velocity
  double omega = 0.0;                              // [rad/s]
  double excursion = 0.0;  // max over t of |xi(t) - xi_gas(t)| [m]: oscillation relative to the gas
  // max over t of |xi(t) - xi_gas(t) / 2| [m]: relative to half the gas path. For Stokes drag it is
  // the gas displacement amplitude A = U0/omega for every size (the relative paths lie on one
  // circle), so that two particles bound a pair's relative oscillation by 2A where the excursions
  // of two large ones give up to 4A: the neighbour-list margin takes the smaller bound (issue 8).
  double half_gas_excursion = 0.0;
  int harmonics() const { return static_cast<int>(cx.size() - 1) / 2; }

  // Integrated velocity at time t (modulo the period) [m/s].
  void velocity(double t_s, double& vx, double& vz) const;
  // Lab displacement since the start of the period, less the mean drift: xi(t) [m].
  void displacement(double t_s, double& xi_x, double& xi_z) const;
  // The same from cos and sin of omega t (a caller sampling many states at one t shares them).
  void displacement_at(double cos_x, double sin_x, double& xi_x, double& xi_z) const;
  // Mean lab velocity [m/s] (x: zero by symmetry; z: the settling velocity in the sound field).
  double mean_x() const { return cx[0]; }
  double mean_z() const { return cz[0]; }
};

// Bound on |xi_a(t) - xi_b(t)| over the period [m]: the relative oscillation of two particles
// (the orthokinetic swing), from the difference of their series; zero for equal states.
double relative_swing(const PeriodicState& a, const PeriodicState& b);
// Bound on |d/dt (xi_a - xi_b)| over the period [m/s]: the sum of the harmonic amplitudes of the
// difference of the two velocity series (the contact search's step bound, docs/averaged.md 4).
double relative_speed_bound(const PeriodicState& a, const PeriodicState& b);

// Computes and caches the periodic state per (radius, density): merged particles take the state of
// their new size. Deterministic: a state depends only on its key.
class PeriodicStates {
 public:
  // class_width > 0: radii in one class of that width in ln R share the state of the class centre
  // exp(k class_width) [m] (docs/averaged.md 1, size classes: memory and set-up time of large
  // lognormal volumes, where every radius differs); 0: one state per exact radius.
  explicit PeriodicStates(const PhysicsSet& physics, int harmonics = 12, double class_width = 0.0);
  const PeriodicState& get(double radius_m, double density_kg_m3);
  // The radius whose state get(radius_m, ...) returns [m].
  double class_radius(double radius_m) const;
  std::size_t size() const { return cache_.size(); }
  void clear() { cache_.clear(); }
  // Body acceleration of the lone state along z [m/s^2] (gravity and buoyancy as configured).
  double body_acceleration(double density_kg_m3) const;

 private:
  PeriodicState compute(double radius_m, double density_kg_m3) const;
  PeriodicState stokes(double radius_m, double density_kg_m3) const;

  struct Key {
    std::uint64_t r, rho;
    friend bool operator==(const Key&, const Key&) = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const { return k.r * 0x9E3779B97F4A7C15ull ^ k.rho; }
  };
  Gas gas_;
  AcousticField field_;
  Drag drag_;
  Entrainment entrainment_;
  BodyForceParams body_;
  int harmonics_;
  double class_width_;
  std::unordered_map<Key, PeriodicState, KeyHash> cache_;
};

}  // namespace sonodem
