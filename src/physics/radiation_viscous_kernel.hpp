#pragma once
// The vector row kernel of the viscous radiation pressure (docs/model.md 6.1) for volumes: the
// force on particle m from its partners kb .. ke-1 of a neighbour list. It evaluates the closed
// form at r >= delta / 4, where its cancellation costs at most three or four digits, and leaves the
// few closer pairs to the exact scalar form (series): it returns how many it left.
#include <cstdint>

#include "core/neighbours.hpp"

// The separation below which the closed form is left to the series: delta / 4 [m].
inline double viscous_kernel_near_m(double delta_m) { return 0.25 * delta_m; }

namespace sonodem {

struct ViscousRowData {
  PackedEntries entries;         // partners and image shifts
  const double *px, *py, *pz;    // positions [m]
  const double *d_re, *d_im;     // source strengths D [N]
  double rc2;                    // cutoff^2 [m^2] (a huge number when there is none)
  double delta;                  // viscous length [m]
  double near_m;                 // pairs closer than this are left to the caller [m]
  double k_acoustic;             // k_a [1/m]; the kernel needs k_a r < 0.1 for every pair
  double prefactor;              // 3 / (8 pi omega^2 rho_g) [s^2 m^3 / kg]
};

struct ViscousRowResult {
  double f[3] = {0.0, 0.0, 0.0};  // force on m [N]
  std::uint64_t evaluated = 0;    // pairs within the cutoff, evaluated here
  std::uint64_t near = 0;         // pairs within the cutoff at r < near_m, left to the caller
};

ViscousRowResult viscous_radiation_row(const ViscousRowData& d, std::uint32_t m, std::int64_t kb, std::int64_t ke);

}  // namespace sonodem
