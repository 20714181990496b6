#pragma once
// Materials (docs/model.md section 1): the carrier gas and the particle relaxation time.
#include "core/vec3.hpp"

namespace sonodem {

struct Gas {
  double viscosity = 1.83e-5;  // eta [Pa s]
  double density = 1.2041;     // rho_g [kg/m^3]
  double sound_speed = 343.0;  // c [m/s]

  double kinematic_viscosity() const { return viscosity / density; }  // nu [m^2/s]
};

// Stokes relaxation time tau = 2 rho_p R^2 / (9 eta) [s] (docs/model.md section 1).
inline double relaxation_time(double radius_m, double density_kg_m3, const Gas& gas) {
  return 2.0 * density_kg_m3 * radius_m * radius_m / (9.0 * gas.viscosity);
}

// Terminal settling speed tau g (1 - rho_g / rho_p) [m/s] (docs/model.md sections 9 and 11).
inline double settling_speed(double radius_m, double density_kg_m3, const Gas& gas, double g_m_s2) {
  return relaxation_time(radius_m, density_kg_m3, gas) * g_m_s2 * (1.0 - gas.density / density_kg_m3);
}

inline double sphere_volume(double radius_m) { return 4.0 / 3.0 * kPi * radius_m * radius_m * radius_m; }

}  // namespace sonodem
