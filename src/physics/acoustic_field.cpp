#include "physics/acoustic_field.hpp"

#include <cmath>

namespace sonodem {

// docs/model.md 2: p_rms = 20 uPa 10^(SPL/20) [Pa], U0 = sqrt(2) p_rms / (rho_g c) [m/s].
double velocity_amplitude_from_spl(double spl_db, const Gas& gas) {
  const double p_rms = 20e-6 * std::pow(10.0, spl_db / 20.0);  // [Pa]
  return std::sqrt(2.0) * p_rms / (gas.density * gas.sound_speed);
}

AcousticField::AcousticField(const AcousticParams& p, const Gas& gas) : params_(p) {
  omega_ = 2.0 * kPi * p.frequency_hz;
  const double k_a = omega_ / gas.sound_speed;  // acoustic wavenumber [1/m]
  if (p.wave == WaveKind::travelling) {
    amplitude_ = p.u0_m_s;
    phase_ = -k_a * p.x0_m;
  } else {
    amplitude_ = p.u0_m_s * std::cos(k_a * p.x0_m);
    phase_ = 0.0;
  }
}

// docs/model.md 2, long-wavelength form: u_ac(t) = A sin(omega t + phi0) [m/s], t in s.
double AcousticField::velocity(double t) const { return amplitude_ * std::sin(omega_ * t + phase_); }

double AcousticField::displacement(double t0, double t1) const {
  // -A/omega [cos(omega t1 + phi0) - cos(omega t0 + phi0)], written as a product of sines so that
  // a short step does not lose digits to cancellation.
  const double half = 0.5 * omega_ * (t1 - t0);
  const double mid = 0.5 * omega_ * (t1 + t0) + phase_;
  return 2.0 * amplitude_ / omega_ * std::sin(mid) * std::sin(half);
}

double AcousticField::lone_particle_velocity(double t, double tau_s) const {
  const double wt = omega_ * tau_s;
  const double q = 1.0 / std::sqrt(1.0 + wt * wt);
  return amplitude_ * q * std::sin(omega_ * t + phase_ - std::atan(wt));
}

}  // namespace sonodem
