#pragma once
// The message passing the simulation needs, behind one interface (the LAMMPS "Comm"): a serial
// implementation for the single-machine build and one over an MPI communicator (mpi_comm.hpp,
// only in the MPI build). Every call is collective over the ranks of the communicator.
#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace sonodem {

// A part of a file that one rank writes (Comm::write_file): `bytes` bytes at `data`, or, where
// `produce` is set, the `bytes` bytes it writes to a stream (a serialisation), passed on to the
// file in chunks of at most 1 MiB as they come, so that they are never held whole.
struct FilePiece {
  std::uint64_t offset = 0;  // [bytes] from the start of the file
  const char* data = nullptr;
  std::uint64_t bytes = 0;
  std::function<void(std::ostream&)> produce;
};

// Writes `n` bytes at file offset `offset`; returns "" or the failure ("write: ...").
using FileSink = std::function<std::string(std::uint64_t offset, const char* data, std::size_t n)>;
// One piece through `sink` (produced, or from its data). Returns "" or the failure: the sink's,
// an exception of `produce` ("serialise: ..."), or a produced length other than `bytes`.
std::string write_piece(const FilePiece& piece, const FileSink& sink);
// What `produce` writes, passed to `sink` from offset `offset` on, in chunks of at most 1 MiB
// (writes of 1 MiB or more uncopied), until the sink fails. Returns the bytes passed on and
// sets `failure` to the sink's first failure; exceptions of `produce` propagate.
std::uint64_t stream_through(const std::function<void(std::ostream&)>& produce, std::uint64_t offset,
                             const FileSink& sink, std::string& failure);

// A byte range of this process's memory (Comm::share_regions).
struct Region {
  void* data = nullptr;
  std::size_t bytes = 0;
};

// One process's write_file: creates or truncates `path`, writes the pieces with pwrite, fsyncs.
// Returns "" or what failed first ("write: No space left on device"); the file is then incomplete.
std::string write_file_posix(const std::string& path, const std::vector<FilePiece>& pieces);

class Comm {
 public:
  virtual ~Comm() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Every rank's bytes, concatenated in rank order, on every rank; counts[r] = bytes of rank r.
  virtual std::vector<char> allgather(const std::vector<char>& mine, std::vector<std::size_t>& counts) = 0;
  // Rank r's regions by_rank[r], copied from rank r into the same regions of every other rank, in
  // place: no send or receive buffers (the arrays shared are up to Q x 24 bytes per particle).
  // Every rank passes the same layout (sizes, order), each with its own addresses.
  virtual void share_regions(const std::vector<std::vector<Region>>& by_rank) = 0;
  // Every rank's bytes on rank 0 (empty elsewhere), as allgather.
  virtual std::vector<char> gather(const std::vector<char>& mine, std::vector<std::size_t>& counts) = 0;
  virtual std::uint64_t sum(std::uint64_t v) = 0;
  virtual int max(int v) = 0;
  virtual double min(double v) = 0;
  virtual void max(int* v, int n) = 0;  // element by element, in place
  virtual void broadcast(std::string& text) = 0;  // rank 0's text on every rank
  // One new file at `path` (created or truncated) of `size` bytes, in which every rank writes its own
  // pieces (MPI-IO), flushed to disk. Returns "" on every rank, or on every rank the first failure
  // ("write: No space left on device", from the lowest failing rank); the file is then incomplete.
  virtual std::string write_file(const std::string& path, std::uint64_t size, const std::vector<FilePiece>& pieces) = 0;
  virtual void barrier() = 0;
  // The ranks with the same color, as a communicator of their own (MPI_Comm_split), ranked as here.
  virtual std::unique_ptr<Comm> split(int color) = 0;
  // Bytes this rank has sent since the start (for the communication volume per step).
  std::uint64_t bytes_sent = 0;
  bool root() const { return rank() == 0; }
};

class SerialComm final : public Comm {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::vector<char> allgather(const std::vector<char>& mine, std::vector<std::size_t>& counts) override {
    counts = {mine.size()};
    return mine;
  }
  void share_regions(const std::vector<std::vector<Region>>&) override {}
  std::vector<char> gather(const std::vector<char>& mine, std::vector<std::size_t>& counts) override {
    return allgather(mine, counts);
  }
  std::uint64_t sum(std::uint64_t v) override { return v; }
  int max(int v) override { return v; }
  double min(double v) override { return v; }
  void max(int*, int) override {}
  void broadcast(std::string&) override {}
  std::string write_file(const std::string& path, std::uint64_t, const std::vector<FilePiece>& pieces) override {
    return write_file_posix(path, pieces);
  }
  void barrier() override {}
  std::unique_ptr<Comm> split(int) override { return std::make_unique<SerialComm>(); }
};

// Appends / reads plain values to / from a byte buffer.
template <class T>
void pack(std::vector<char>& buf, const T& v) {
  const char* b = reinterpret_cast<const char*>(&v);
  buf.insert(buf.end(), b, b + sizeof(T));
}
template <class T>
T unpack(const char*& cursor) {
  T v;
  std::copy(cursor, cursor + sizeof(T), reinterpret_cast<char*>(&v));
  cursor += sizeof(T);
  return v;
}

}  // namespace sonodem
