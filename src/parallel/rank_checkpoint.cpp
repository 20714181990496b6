#include "parallel/rank_checkpoint.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "io/checkpoint.hpp"
#include "parallel/rank_share.hpp"

namespace sonodem {

namespace fs = std::filesystem;

namespace {

// The row starts of the whole list: the other ranks' rows are empty here, so the element-wise
// maximum over the ranks is each row's owner's length.
std::vector<std::uint32_t> whole_row_starts(Comm& comm, const NeighbourList& list) {
  const std::size_t n = list.particles();
  std::vector<int> length(n);
  for (std::size_t i = 0; i < n; ++i) length[i] = static_cast<int>(list.end(i) - list.begin(i));
  comm.max(length.data(), static_cast<int>(n));
  std::vector<std::uint32_t> start(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) start[i + 1] = start[i] + static_cast<std::uint32_t>(length[i]);
  return start;
}

struct PieceCrc {
  std::uint64_t offset, bytes;
  std::uint32_t crc, unused = 0;  // no uninitialised padding goes out
};

// Rank 0: the CRC-32 of the whole file before its trailer, from the head, every rank's pieces (in
// file order, checked to tile the entries exactly) and the tail. Empty `error` on success.
std::uint32_t whole_crc(const CheckpointFrame& frame, std::vector<PieceCrc> pieces, std::uint64_t entry_bytes,
                        std::string& error) {
  std::sort(pieces.begin(), pieces.end(), [](const PieceCrc& a, const PieceCrc& b) { return a.offset < b.offset; });
  std::uint32_t crc = frame.head_crc;
  std::uint64_t at = frame.head.bytes;
  for (const PieceCrc& p : pieces) {
    if (p.offset != at) error = "internal error: the ranks' neighbour-list entries do not tile the checkpoint";
    crc = checkpoint_crc_combine(crc, p.crc, p.bytes);
    at += p.bytes;
  }
  if (at != frame.head.bytes + entry_bytes) error = "internal error: neighbour-list entries missing from the checkpoint";
  return checkpoint_crc_combine(crc, frame.tail_crc, frame.tail.bytes);
}

// Rank 0's strategy with every rank's contact candidates, while it lives: the head and tail
// rank 0 writes are serialised from it.
class ContactsOnRoot {
 public:
  ContactsOnRoot(Comm& comm, VerletCellStrategy& strategy) : strategy_(strategy), all_(gather_contacts(comm, strategy)) {
    if (comm.root()) std::swap(all_, strategy_.mutable_contacts()), swapped_ = true;
  }
  ~ContactsOnRoot() {
    if (swapped_) std::swap(all_, strategy_.mutable_contacts());
  }
  ContactsOnRoot(const ContactsOnRoot&) = delete;
  ContactsOnRoot& operator=(const ContactsOnRoot&) = delete;

 private:
  VerletCellStrategy& strategy_;
  std::vector<ContactPair> all_;
  bool swapped_ = false;
};

// Rank 0's message on every rank; throws it when it is not empty.
void throw_if_root_failed(Comm& comm, std::string error) {
  comm.broadcast(error);
  if (!error.empty()) throw std::runtime_error(error);
}

}  // namespace

std::vector<FilePiece> entry_pieces(const NeighbourList& list, const std::vector<int>& owner, int rank,
                                    const std::vector<std::uint32_t>& start, std::uint64_t head_bytes) {
  std::vector<OwnerRun> runs;
  owner_runs(owner, runs);
  std::vector<FilePiece> pieces;
  for (const OwnerRun& run : runs) {
    const std::uint64_t entries = start[run.end] - start[run.begin];
    if (run.rank != rank || entries == 0) continue;
    pieces.push_back({head_bytes + 4 * std::uint64_t{start[run.begin]},
                      reinterpret_cast<const char*>(list.words() + list.begin(run.begin)), 4 * entries, {}});
  }
  return pieces;
}

void write_rank_checkpoint(const fs::path& file, const Simulation& sim, VerletCellStrategy& strategy,
                           VolumeOutputs& outputs, std::uint64_t case_hash, Comm& comm) {
  const NeighbourList& list = sim.neighbour_list();
  if (comm.max(list.image_bits()) != -comm.max(-list.image_bits()))
    throw std::logic_error("the ranks' neighbour lists pack their entries differently");
  const std::vector<std::uint32_t> start = whole_row_starts(comm, list);
  const std::uint64_t entry_bytes = 4 * std::uint64_t{start.back()};

  // Rank 0: the head and tail, with every rank's contact candidates in the strategy's block.
  const ContactsOnRoot contacts(comm, strategy);
  CheckpointFrame frame;
  std::string error;
  if (comm.root()) {
    try {
      frame = checkpoint_frame(sim, start, strategy, outputs, case_hash);
    } catch (const std::exception& e) {  // the outputs cannot be flushed (a full disk)
      error = e.what();
    }
  }
  throw_if_root_failed(comm, error);
  const std::uint64_t head_bytes = comm.sum(comm.root() ? frame.head.bytes : 0);

  std::vector<FilePiece> pieces = entry_pieces(list, strategy.owners(), comm.rank(), start, head_bytes);
  std::vector<char> crcs;
  for (const FilePiece& p : pieces) pack(crcs, PieceCrc{p.offset, p.bytes, checkpoint_crc(p.data, p.bytes), 0});
  std::vector<std::size_t> counts;
  const std::vector<char> all = comm.gather(crcs, counts);
  std::uint32_t crc = 0;
  const std::uint64_t tail_at = head_bytes + entry_bytes;
  const std::uint64_t size = tail_at + frame.tail.bytes + sizeof crc;  // on rank 0, which alone has the tail
  if (comm.root()) {
    std::vector<PieceCrc> every(all.size() / sizeof(PieceCrc));
    std::memcpy(every.data(), all.data(), every.size() * sizeof(PieceCrc));
    crc = whole_crc(frame, std::move(every), entry_bytes, error);
    pieces.push_back(frame.head);
    pieces.push_back(frame.tail);
    pieces.push_back({tail_at + frame.tail.bytes, reinterpret_cast<const char*>(&crc), sizeof crc, {}});
  }
  throw_if_root_failed(comm, error);

  const fs::path tmp = file.string() + ".tmp";
  std::string failure = comm.write_file(tmp.string(), comm.sum(comm.root() ? size : 0), pieces);  // rank 0's size
  if (comm.root()) {
    if (failure.empty() && ::rename(tmp.c_str(), file.c_str()) != 0) failure = std::string("rename: ") + std::strerror(errno);
    if (!failure.empty()) {
      ::unlink(tmp.c_str());  // the previous checkpoint stays; no partial file is left beside it
      failure = checkpoint_write_error(tmp, failure);
    }
  }
  throw_if_root_failed(comm, failure);  // also: the file is complete before any rank goes on
}

}  // namespace sonodem
