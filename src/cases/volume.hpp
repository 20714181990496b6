#pragma once
// The 3D representative volume (docs/model.md section 10): a cubic periodic box of lognormal
// particles, sized from N and N0, with wake cutoff r_c = a R_pm.
#include "core/simulation.hpp"
#include "io/case_def.hpp"

namespace sonodem {

struct VolumeGeometry {
  double edge_m;    // L = (N / N0)^(1/3)
  double cutoff_m;  // r_c
  double skin_m;    // Verlet skin
};

VolumeGeometry volume_geometry(const CaseDef& def);

// Refuses a neighbour search wider than kMaxSearchEdges box edges or a neighbour list of more
// than kMaxNeighbourEntries entries (4 bytes each, 4 GB; the row starts are 32-bit offsets),
// naming the keys that set them.
inline constexpr double kMaxSearchEdges = 20.0;
inline constexpr double kMaxNeighbourEntries = 1e9;
void check_volume_geometry(const CaseDef& def, const VolumeGeometry& geo);

// Lognormal radii and uniform non-overlapping positions from run.seed, each particle on the
// periodic state of a lone particle of its size.
Particles sample_volume_particles(const CaseDef& def, const PhysicsSet& physics, const VolumeGeometry& geo);

// The simulation of a volume case, from t = 0 (throws ConfigError for an unstable Verlet step).
Simulation make_volume_simulation(const CaseDef& def);

}  // namespace sonodem
