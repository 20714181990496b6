#include "parallel/mpi_comm.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace sonodem {

namespace {
// Byte counts and displacements as MPI's ints (a buffer above 2 GiB per rank is refused).
std::vector<int> as_ints(const std::vector<std::size_t>& v) {
  std::vector<int> out(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (v[k] > static_cast<std::size_t>(INT32_MAX)) throw std::runtime_error("MPI message above 2 GiB");
    out[k] = static_cast<int>(v[k]);
  }
  return out;
}
std::vector<int> offsets(const std::vector<int>& counts) {
  std::vector<int> d(counts.size(), 0);
  if (!counts.empty()) std::partial_sum(counts.begin(), counts.end() - 1, d.begin() + 1);
  return d;
}
}  // namespace

int MpiComm::rank() const {
  int r = 0;
  MPI_Comm_rank(comm_, &r);
  return r;
}

int MpiComm::size() const {
  int s = 1;
  MPI_Comm_size(comm_, &s);
  return s;
}

std::vector<char> MpiComm::allgather(const std::vector<char>& mine, std::vector<std::size_t>& counts) {
  const int n = size();
  std::uint64_t my_count = mine.size();
  std::vector<std::uint64_t> all(static_cast<std::size_t>(n));
  MPI_Allgather(&my_count, 1, MPI_UINT64_T, all.data(), 1, MPI_UINT64_T, comm_);
  counts.assign(all.begin(), all.end());
  bytes_sent += sizeof my_count * static_cast<std::uint64_t>(n - 1);
  const auto c = as_ints(counts);
  const auto d = offsets(c);
  std::vector<char> out(static_cast<std::size_t>(d.back() + c.back()));
  if (out.empty()) return out;  // nothing to send anywhere (contact searches, mostly)
  MPI_Allgatherv(mine.data(), static_cast<int>(mine.size()), MPI_BYTE, out.data(), c.data(), d.data(), MPI_BYTE, comm_);
  bytes_sent += mine.size() * static_cast<std::uint64_t>(n - 1);
  return out;
}

namespace {
// MPI counts are ints: regions are described in chunks of at most 1 GiB.
constexpr std::size_t kChunkBytes = std::size_t{1} << 30;

// The regions as one datatype of absolute addresses (used with MPI_BOTTOM); MPI_DATATYPE_NULL
// when they hold no bytes.
MPI_Datatype regions_type(const std::vector<Region>& regions, std::uint64_t& bytes) {
  std::vector<int> lengths;
  std::vector<MPI_Aint> addresses;
  bytes = 0;
  for (const Region& g : regions)
    for (std::size_t done = 0; done < g.bytes;) {
      const std::size_t part = std::min(kChunkBytes, g.bytes - done);
      MPI_Aint address = 0;
      MPI_Get_address(static_cast<char*>(g.data) + done, &address);
      lengths.push_back(static_cast<int>(part));
      addresses.push_back(address);
      done += part;
      bytes += part;
    }
  if (lengths.empty()) return MPI_DATATYPE_NULL;
  MPI_Datatype type = MPI_DATATYPE_NULL;
  MPI_Type_create_hindexed(static_cast<int>(lengths.size()), lengths.data(), addresses.data(), MPI_BYTE, &type);
  MPI_Type_commit(&type);
  return type;
}
}  // namespace

// One non-blocking broadcast per rank with regions, each of a derived datatype over the regions
// themselves: the library copies straight between the arrays (the gather it replaces packed into
// a send buffer, received into a buffer of every rank's part, and unpacked: 1.5 times the shared
// arrays in buffers, about 230 MB per rank for 4 x 10^5 particles of the averaged integrator).
void MpiComm::share_regions(const std::vector<std::vector<Region>>& by_rank) {
  const int n = size();
  std::vector<MPI_Datatype> types;
  std::vector<MPI_Request> requests;
  types.reserve(by_rank.size());
  requests.reserve(by_rank.size());
  for (int r = 0; r < n && static_cast<std::size_t>(r) < by_rank.size(); ++r) {
    std::uint64_t bytes = 0;
    const MPI_Datatype type = regions_type(by_rank[static_cast<std::size_t>(r)], bytes);
    if (type == MPI_DATATYPE_NULL) continue;  // the same on every rank: the layout is shared
    types.push_back(type);
    requests.push_back(MPI_REQUEST_NULL);
    MPI_Ibcast(MPI_BOTTOM, 1, type, r, comm_, &requests.back());
    if (r == rank()) bytes_sent += bytes * static_cast<std::uint64_t>(n - 1);
  }
  MPI_Waitall(static_cast<int>(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  for (MPI_Datatype& t : types) MPI_Type_free(&t);
}

std::vector<char> MpiComm::gather(const std::vector<char>& mine, std::vector<std::size_t>& counts) {
  const int n = size();
  std::uint64_t my_count = mine.size();
  std::vector<std::uint64_t> all(static_cast<std::size_t>(n));
  MPI_Gather(&my_count, 1, MPI_UINT64_T, all.data(), 1, MPI_UINT64_T, 0, comm_);
  counts.assign(all.begin(), all.end());
  std::vector<char> out;
  std::vector<int> c, d;
  if (root()) {
    c = as_ints(counts);
    d = offsets(c);
    out.resize(static_cast<std::size_t>(d.back() + c.back()));
  }
  MPI_Gatherv(mine.data(), static_cast<int>(mine.size()), MPI_BYTE, out.data(), c.data(), d.data(), MPI_BYTE, 0, comm_);
  if (!root()) bytes_sent += mine.size();
  if (!root()) counts.clear();
  return out;
}

std::uint64_t MpiComm::sum(std::uint64_t v) {
  std::uint64_t out = 0;
  MPI_Allreduce(&v, &out, 1, MPI_UINT64_T, MPI_SUM, comm_);
  bytes_sent += sizeof v;
  return out;
}

int MpiComm::max(int v) {
  int out = 0;
  MPI_Allreduce(&v, &out, 1, MPI_INT, MPI_MAX, comm_);
  bytes_sent += sizeof v;
  return out;
}

double MpiComm::min(double v) {
  double out = 0.0;
  MPI_Allreduce(&v, &out, 1, MPI_DOUBLE, MPI_MIN, comm_);
  bytes_sent += sizeof v;
  return out;
}

void MpiComm::max(int* v, int n) {
  MPI_Allreduce(MPI_IN_PLACE, v, n, MPI_INT, MPI_MAX, comm_);
  bytes_sent += sizeof(int) * static_cast<std::uint64_t>(n);
}

void MpiComm::broadcast(std::string& text) {
  std::uint64_t n = text.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, 0, comm_);
  text.resize(n);
  MPI_Bcast(text.data(), static_cast<int>(n), MPI_CHAR, 0, comm_);
}

namespace {
std::string mpi_failure(const char* what, int code) {
  char text[MPI_MAX_ERROR_STRING];
  int n = 0;
  MPI_Error_string(code, text, &n);
  return std::string(what) + ": " + std::string(text, static_cast<std::size_t>(n));
}

// This rank's pieces, in chunks of at most 1 GiB (MPI counts are ints). Returns "" or the failure.
std::string write_pieces(MPI_File fh, const std::vector<FilePiece>& pieces) {
  const FileSink sink = [fh](std::uint64_t offset, const char* data, std::size_t bytes) -> std::string {
    for (std::size_t done = 0; done < bytes;) {
      const auto n = static_cast<int>(std::min(kChunkBytes, bytes - done));
      MPI_Status status;
      const int rc = MPI_File_write_at(fh, static_cast<MPI_Offset>(offset + done), const_cast<char*>(data + done), n,
                                       MPI_BYTE, &status);
      if (rc != MPI_SUCCESS) return mpi_failure("write", rc);
      int written = 0;
      MPI_Get_count(&status, MPI_BYTE, &written);
      if (written != n) return "write: " + std::to_string(written) + " of " + std::to_string(n) + " bytes written";
      done += static_cast<std::size_t>(n);
    }
    return {};
  };
  for (const FilePiece& piece : pieces) {
    std::string failure = write_piece(piece, sink);
    if (!failure.empty()) return failure;
  }
  return {};
}
}  // namespace

// Collective (MPI-IO; file errors return codes by default): open, size, each rank's pieces, sync.
// After a failed write every rank still reaches the collective sync and close. MPI_File_open is
// collective too: a rank whose open fails while the others' succeed (not one file system) is not
// handled.
std::string MpiComm::write_file(const std::string& path, std::uint64_t file_bytes, const std::vector<FilePiece>& pieces) {
  MPI_File fh = MPI_FILE_NULL;
  std::string error;
  int rc = MPI_File_open(comm_, path.c_str(), MPI_MODE_WRONLY | MPI_MODE_CREATE, MPI_INFO_NULL, &fh);
  if (rc != MPI_SUCCESS) {
    error = mpi_failure("open", rc);
  } else {
    rc = MPI_File_set_size(fh, static_cast<MPI_Offset>(file_bytes));  // truncates an older file of that name
    if (rc != MPI_SUCCESS) error = mpi_failure("set size", rc);
    if (error.empty()) error = write_pieces(fh, pieces);
    rc = MPI_File_sync(fh);  // collective: every rank reaches it, whatever failed before
    if (rc != MPI_SUCCESS && error.empty()) error = mpi_failure("sync", rc);
    rc = MPI_File_close(&fh);
    if (rc != MPI_SUCCESS && error.empty()) error = mpi_failure("close", rc);
  }
  // Every rank reports the failure of the lowest failing rank.
  const int ranks = size(), mine = error.empty() ? ranks : rank();
  int first = 0;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm_);
  if (first == ranks) return {};
  std::uint64_t n = error.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, first, comm_);
  error.resize(n);
  MPI_Bcast(error.data(), static_cast<int>(n), MPI_CHAR, first, comm_);
  return error;
}

void MpiComm::barrier() { MPI_Barrier(comm_); }

std::unique_ptr<Comm> MpiComm::split(int color) {
  MPI_Comm part;
  MPI_Comm_split(comm_, color, rank(), &part);
  return std::make_unique<MpiComm>(part, true);
}

MpiComm::~MpiComm() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (owned_ && !finalized) MPI_Comm_free(&comm_);
}

}  // namespace sonodem
