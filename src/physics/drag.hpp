#pragma once
// Drag laws (docs/model.md section 4, paper Eqs. 2 and 7): F_d = C s with
//   Stokes: C = 6 pi eta R
//   Oseen:  C = 6 pi eta R (1 + 3 Re / 16),  Re = 2 R |s| / nu
#include "physics/gas.hpp"

namespace sonodem {

enum class DragLaw { stokes, oseen };

struct Drag {
  DragLaw law = DragLaw::oseen;
  double viscosity = 1.83e-5;    // eta [Pa s]
  double kinematic_visc = 1.52e-5;  // nu [m^2/s]

  static Drag make(DragLaw law, const Gas& gas) { return {law, gas.viscosity, gas.kinematic_viscosity()}; }

  // Drag coefficient C [N s/m] of a sphere of radius R [m] at slip speed |s| [m/s].
  double coefficient(double radius_m, double slip_speed_m_s) const {
    const double stokes = 6.0 * kPi * viscosity * radius_m;
    if (law == DragLaw::stokes) return stokes;
    return stokes * (1.0 + 3.0 * radius_m * slip_speed_m_s / (8.0 * kinematic_visc));
  }
};

}  // namespace sonodem
