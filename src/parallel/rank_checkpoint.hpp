#pragma once
// The checkpoint of a run shared among ranks (RankShare), written in parallel into the one file
// that write_checkpoint writes for the whole state, byte for byte (so that a run resumes on any
// rank count, and the file does not depend on how many ranks wrote it): each rank writes the
// neighbour-list entries of its own rows, nearly all of the file, with MPI-IO (Comm::write_file);
// rank 0 writes the rest (header, particles, row starts, contact candidates, outputs, integrator
// state). The CRC-32 is combined from one CRC per run of rows. Gathered: the row lengths (4 bytes
// per particle, every rank), the contact candidates and the CRCs (rank 0). Written as
// `FILE.tmp`, then renamed, as in one process.
#include <cstdint>
#include <filesystem>

#include "core/simulation.hpp"
#include "core/verlet_list.hpp"
#include "io/volume_outputs.hpp"
#include "parallel/comm.hpp"

namespace sonodem {

// Collective. Throws std::runtime_error on every rank when the file cannot be written (the
// previous checkpoint is then kept).
void write_rank_checkpoint(const std::filesystem::path& file, const Simulation& sim, VerletCellStrategy& strategy,
                           VolumeOutputs& outputs, std::uint64_t case_hash, Comm& comm);

// Its part that needs no communication: the pieces of the file that `rank` writes, one per run of
// its own non-empty rows, the entries of `list` (its own rows) at their place in the file, for the
// row starts `start` of the whole list and `head_bytes` before the first entry.
std::vector<FilePiece> entry_pieces(const NeighbourList& list, const std::vector<int>& owner, int rank,
                                    const std::vector<std::uint32_t>& start, std::uint64_t head_bytes);

}  // namespace sonodem
