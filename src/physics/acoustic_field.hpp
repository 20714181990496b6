#pragma once
// Acoustic field (docs/model.md section 2), in the long-wavelength form: evaluated at one reference
// position x0 for all particles, u_ac(t) = A sin(omega t + phi0) e_x.
//   travelling wave: A = U0,             phi0 = -k_a x0
//   standing wave:   A = U0 cos(k_a x0), phi0 = 0       (velocity antinode at x = 0)
#include "physics/gas.hpp"

namespace sonodem {

enum class WaveKind { travelling, standing };

// Velocity amplitude from the sound pressure level: U0 = sqrt(2) 20e-6 10^(SPL/20) / (rho_g c).
double velocity_amplitude_from_spl(double spl_db, const Gas& gas);  // [m/s]

struct AcousticParams {
  double frequency_hz = 1400.0;  // f [Hz]
  double u0_m_s = 0.0;           // U0 [m/s], at the antinode for a standing wave
  WaveKind wave = WaveKind::travelling;
  double x0_m = 0.0;             // reference position of the long-wavelength field [m]
};

class AcousticField {
 public:
  AcousticField() = default;
  AcousticField(const AcousticParams& p, const Gas& gas);

  double omega() const { return omega_; }                   // [rad/s]
  double period() const { return 1.0 / params_.frequency_hz; }  // [s]
  double amplitude() const { return amplitude_; }           // A [m/s] at x0
  double phase() const { return phase_; }                   // phi0 [rad]
  const AcousticParams& params() const { return params_; }

  // Gas velocity along e_x at time t [m/s].
  double velocity(double t) const;
  // Exact integral of the gas velocity over [t0, t1] [m].
  double displacement(double t0, double t1) const;
  // Velocity of a lone Stokes particle of relaxation time tau on its periodic steady state at t:
  // A q sin(omega t + phi0 - atan(omega tau)), q = 1/sqrt(1 + (omega tau)^2) (docs/model.md 4, 9).
  double lone_particle_velocity(double t, double tau_s) const;

 private:
  AcousticParams params_;
  double omega_ = 0.0, amplitude_ = 0.0, phase_ = 0.0;
};

}  // namespace sonodem
