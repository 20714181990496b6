#pragma once
// Checkpoints of a volume run: everything the future of the run depends on (particles in their
// current order, counters, the neighbour list with its partner order, the Verlet reference
// positions and contact candidates, the output files' lengths). The file carries a format version
// and a CRC-32 over all of it (layout in docs/volume.md); it is written atomically (a temporary
// file, fsync, rename), so that a kill at any moment leaves the previous checkpoint intact.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "core/simulation.hpp"
#include "core/verlet_list.hpp"
#include "io/case_def.hpp"
#include "io/volume_outputs.hpp"
#include "parallel/comm.hpp"

namespace sonodem {

// 3: neighbour-list entries packed in one 32-bit word each (issue 8); 2 stored three doubles of
// image shift per entry.
inline constexpr std::uint32_t kCheckpointVersion = 3;

// A checkpoint that cannot be used (missing, truncated, corrupted, another format version, another
// case): bad input to `sonodem resume`, exit status 2. Nothing has been modified when it is thrown.
struct CheckpointError : ConfigError {
  using ConfigError::ConfigError;
};

std::uint64_t fnv1a_hash(std::string_view text);

// Throws std::runtime_error when the file cannot be written completely (a full disk); the previous
// checkpoint is then left as it was.
void write_checkpoint(const std::filesystem::path& file, const Simulation& sim, const VerletCellStrategy& strategy,
                      VolumeOutputs& outputs, std::uint64_t case_hash);

// Restores into a simulation made from the same case; throws CheckpointError, before anything in
// the run directory is changed, on a damaged, foreign or mismatched file. The file's case hash
// must be case_hash or earlier_hash (checkpoints written before the hash left out run.t_end).
void read_checkpoint(const std::filesystem::path& file, Simulation& sim, VerletCellStrategy& strategy,
                     VolumeOutputs& outputs, std::uint64_t case_hash, std::uint64_t earlier_hash);

// The file of write_checkpoint in parts, for writers that place the neighbour list's entries
// themselves (the ranks of an MPI run, src/parallel/rank_checkpoint.cpp): `head` (the file header
// and the payload up to the entries, for `start`, the row starts of the whole list) at offset 0,
// then 4 start.back() bytes of entries, then `tail` (the rest of the payload), then the CRC-32 of
// all of it (checkpoint_crc, combined over the parts with checkpoint_crc_combine). Head and tail
// are produced pieces: their sizes and CRCs come from serialising them once here, and their bytes
// from serialising them again as the file is written, so that no copy of the state is held (the
// particles and the averaged integrator's history paths are most of them: 456 bytes per particle).
// They refer to sim, start, strategy and outputs, which must not change until the file is written.
struct CheckpointFrame {
  FilePiece head, tail;  // tail.offset: head.bytes + the entries' bytes
  std::uint32_t head_crc = 0, tail_crc = 0;
};
CheckpointFrame checkpoint_frame(const Simulation& sim, const std::vector<std::uint32_t>& start,
                                 const VerletCellStrategy& strategy, VolumeOutputs& outputs, std::uint64_t case_hash);
// `before`: the CRC-32 of the bytes that precede these (it continues that CRC).
std::uint32_t checkpoint_crc(const char* data, std::size_t n, std::uint32_t before = 0);
// The CRC-32 of A followed by B from those of A and B (B's length in bytes).
std::uint32_t checkpoint_crc_combine(std::uint32_t a, std::uint32_t b, std::uint64_t b_bytes);
// "cannot write checkpoint 'FILE' (WHAT): ...; the previous checkpoint is kept" for a failure
// ("write: No space left on device") while writing the temporary file `tmp`.
std::string checkpoint_write_error(const std::filesystem::path& tmp, const std::string& failure);

// A hash of the simulation state (positions, velocities, radii, densities, ids, counters):
// equal hashes mean bit-identical states.
std::uint64_t state_hash(const Simulation& sim);

}  // namespace sonodem
