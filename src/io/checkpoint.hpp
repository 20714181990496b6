#pragma once
// Checkpoints of a volume run: everything the future of the run depends on (particles in their
// current order, counters, the neighbour list with its partner order, the Verlet reference
// positions and contact candidates, the output files' lengths). Written atomically: a temporary
// file, fsync, rename, so that a kill at any moment leaves the previous checkpoint intact.
#include <cstdint>
#include <filesystem>
#include <string_view>

#include "core/simulation.hpp"
#include "core/verlet_list.hpp"
#include "io/volume_outputs.hpp"

namespace sonodem {

std::uint64_t fnv1a_hash(std::string_view text);

void write_checkpoint(const std::filesystem::path& file, const Simulation& sim, const VerletCellStrategy& strategy,
                      VolumeOutputs& outputs, std::uint64_t case_hash);

// Restores into a simulation made from the same case; throws on a mismatch or a damaged file.
void read_checkpoint(const std::filesystem::path& file, Simulation& sim, VerletCellStrategy& strategy,
                     VolumeOutputs& outputs, std::uint64_t case_hash);

// A hash of the simulation state (positions, velocities, radii, densities, ids, counters):
// equal hashes mean bit-identical states.
std::uint64_t state_hash(const Simulation& sim);

}  // namespace sonodem
