#include "io/checkpoint.hpp"

#include <fmt/format.h>
#include <unistd.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <functional>
#include <sstream>

#include "core/serialize.hpp"

namespace sonodem {

namespace fs = std::filesystem;

namespace {
// Layout (docs/volume.md): magic, version, byte-order mark, reserved, payload size, case hash,
// payload, CRC-32 of everything before it. All integers little-endian (this machine's order; the
// byte-order mark refuses a file from a big-endian machine).
constexpr char kMagic[12] = {'S', 'O', 'N', 'O', 'D', 'E', 'M', '-', 'C', 'K', 'P', 'T'};
constexpr std::uint32_t kByteOrder = 0x01020304u;
constexpr std::size_t kHeaderSize = 40, kTrailerSize = 4;

template <class T>
T load_at(const std::string& bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof(T));
  return v;
}

void save_particles(std::ostream& out, const Particles& p) {
  for (const auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.radius, &p.density}) write_vector(out, *v);
  write_vector(out, p.id);
}
void load_particles(std::istream& in, Particles& p) {
  for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.radius, &p.density}) read_vector(in, *v);
  read_vector(in, p.id);
  for (const auto* v : {&p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.radius, &p.density})
    if (v->size() != p.x.size()) throw std::runtime_error("particle arrays of different lengths");
  if (p.id.size() != p.x.size()) throw std::runtime_error("particle arrays of different lengths");
}

void write_file_atomically(const fs::path& file, const std::vector<FilePiece>& pieces) {
  const fs::path tmp = file.string() + ".tmp";
  std::string failure = write_file_posix(tmp.string(), pieces);
  if (failure.empty() && ::rename(tmp.c_str(), file.c_str()) != 0)  // atomic on POSIX
    failure = std::string("rename: ") + std::strerror(errno);
  if (failure.empty()) return;
  ::unlink(tmp.c_str());  // the previous checkpoint stays; no partial file is left beside it
  throw std::runtime_error(checkpoint_write_error(tmp, failure));
}

std::string header_bytes(std::uint64_t payload_bytes, std::uint64_t case_hash) {
  std::ostringstream out(std::ios::binary);
  out.write(kMagic, sizeof kMagic);
  write_value(out, kCheckpointVersion);
  write_value(out, kByteOrder);
  write_value(out, std::uint32_t{0});
  write_value(out, payload_bytes);
  write_value(out, case_hash);
  return out.str();
}

// The file's header checked (magic, size, version, byte order, payload size) and its CRC-32
// taken in 1 MiB reads, then the case hash: the file is never held whole. Returns the payload's
// size in bytes; the payload is the kHeaderSize bytes on, followed by the CRC.
std::uint64_t verified_payload(const fs::path& file, std::uint64_t case_hash, std::uint64_t earlier_hash) {
  const std::string name = file.string();
  std::error_code ec;
  const std::uint64_t size = fs::file_size(file, ec);
  std::ifstream in(file, std::ios::binary);
  if (!in || ec) throw CheckpointError(fmt::format("no readable checkpoint '{}'", name));
  std::string header(std::min<std::uint64_t>(size, kHeaderSize), '\0');
  if (!in.read(header.data(), static_cast<std::streamsize>(header.size())))
    throw CheckpointError(fmt::format("no readable checkpoint '{}'", name));
  if (header.size() < sizeof kMagic || std::memcmp(header.data(), kMagic, sizeof kMagic) != 0)
    throw CheckpointError(fmt::format("'{}' is not a sonodem checkpoint", name));
  if (size < kHeaderSize + kTrailerSize)
    throw CheckpointError(fmt::format("checkpoint '{}' is truncated: {} bytes", name, size));
  const auto version = load_at<std::uint32_t>(header, 12);
  if (version != kCheckpointVersion) {
    const bool v1 = header.compare(12, 3, "-01") == 0;
    throw CheckpointError(fmt::format("checkpoint '{}' has format version {}; this sonodem reads version {} only",
                                      name, v1 ? "1 (before checksums)" : std::to_string(version), kCheckpointVersion));
  }
  if (load_at<std::uint32_t>(header, 16) != kByteOrder)
    throw CheckpointError(fmt::format("checkpoint '{}' was written with another byte order", name));
  const auto payload = load_at<std::uint64_t>(header, 24);
  if (payload != size - kHeaderSize - kTrailerSize)
    throw CheckpointError(fmt::format("checkpoint '{}' is truncated or damaged: {} bytes, the header says {}", name,
                                      size, payload + kHeaderSize + kTrailerSize));
  std::uint32_t actual = checkpoint_crc(header.data(), header.size());
  std::vector<char> chunk(std::size_t{1} << 20);
  for (std::uint64_t left = payload; left > 0;) {
    const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(left, chunk.size()));
    if (!in.read(chunk.data(), static_cast<std::streamsize>(n)))
      throw CheckpointError(fmt::format("no readable checkpoint '{}'", name));
    actual = checkpoint_crc(chunk.data(), n, actual);
    left -= n;
  }
  std::uint32_t stored = 0;
  if (!in.read(reinterpret_cast<char*>(&stored), sizeof stored))
    throw CheckpointError(fmt::format("no readable checkpoint '{}'", name));
  if (stored != actual)
    throw CheckpointError(fmt::format("checkpoint '{}' is corrupted: CRC-32 {:08x}, stored {:08x}", name, actual, stored));
  if (const auto stored_hash = load_at<std::uint64_t>(header, 32); stored_hash != case_hash && stored_hash != earlier_hash)
    throw CheckpointError(fmt::format("checkpoint '{}' belongs to another case than the run's case.toml", name));
  return payload;
}
}  // namespace

std::uint32_t checkpoint_crc(const char* data, std::size_t n, std::uint32_t before) {
  uLong crc = before;
  while (n > 0) {  // zlib takes uInt lengths
    const auto chunk = static_cast<uInt>(std::min<std::size_t>(n, 1u << 30));
    crc = ::crc32(crc, reinterpret_cast<const Bytef*>(data), chunk);
    data += chunk;
    n -= chunk;
  }
  return static_cast<std::uint32_t>(crc);
}

std::uint32_t checkpoint_crc_combine(std::uint32_t a, std::uint32_t b, std::uint64_t b_bytes) {
  return static_cast<std::uint32_t>(::crc32_combine64(a, b, static_cast<z_off64_t>(b_bytes)));
}

std::string checkpoint_write_error(const fs::path& tmp, const std::string& failure) {
  const auto colon = failure.find(": ");
  const std::string what = failure.substr(0, colon), why = colon == std::string::npos ? "" : failure.substr(colon + 2);
  return fmt::format("cannot write checkpoint '{}' ({}): {}; the previous checkpoint is kept", tmp.string(), what, why);
}

std::uint64_t fnv1a_hash(std::string_view text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

// The entries of the list are written from the list itself, head and tail as they are serialised:
// no copy of the state.
void write_checkpoint(const fs::path& file, const Simulation& sim, const VerletCellStrategy& strategy,
                      VolumeOutputs& outputs, std::uint64_t case_hash) {
  const NeighbourList& list = sim.neighbour_list();
  const CheckpointFrame frame = checkpoint_frame(sim, list.row_starts(), strategy, outputs, case_hash);
  const char* entries = reinterpret_cast<const char*>(list.words());
  const std::uint64_t entry_bytes = 4 * std::uint64_t{list.entries()};
  std::uint32_t crc = checkpoint_crc_combine(frame.head_crc, checkpoint_crc(entries, entry_bytes), entry_bytes);
  crc = checkpoint_crc_combine(crc, frame.tail_crc, frame.tail.bytes);
  write_file_atomically(file, {frame.head,
                               {frame.head.bytes, entries, entry_bytes, {}},
                               frame.tail,
                               {frame.tail.offset + frame.tail.bytes, reinterpret_cast<const char*>(&crc), sizeof crc, {}}});
}

namespace {
struct Measured {
  std::uint64_t bytes;
  std::uint32_t crc;
};
// The size of what `produce` writes and, unless `count_only`, its CRC-32, without keeping it.
Measured measure(const std::function<void(std::ostream&)>& produce, bool count_only) {
  std::uint32_t crc = 0;
  std::string failure;
  const FileSink take_crc = [&crc, count_only](std::uint64_t, const char* data, std::size_t n) {
    if (!count_only) crc = checkpoint_crc(data, n, crc);
    return std::string();
  };
  const std::uint64_t bytes = stream_through(produce, 0, take_crc, failure);
  return {bytes, crc};
}
}  // namespace

CheckpointFrame checkpoint_frame(const Simulation& sim, const std::vector<std::uint32_t>& start,
                                 const VerletCellStrategy& strategy, VolumeOutputs& outputs, std::uint64_t case_hash) {
  const auto head_payload = [&sim, &start](std::ostream& out) {
    write_value(out, sim.counters());
    save_particles(out, sim.particles());
    sim.neighbour_list().save_head(out, start);
  };
  std::function<void(std::ostream&)> tail = [&sim, &strategy, &outputs](std::ostream& out) {
    sim.neighbour_list().save_padding(out);
    strategy.save(out);
    outputs.save(out);  // flushes the outputs: throws on a full disk, here, before any file is opened
    sim.integrator().save(out, sim);
  };
  const Measured head_measured = measure(head_payload, true), tail_measured = measure(tail, false);
  const std::uint64_t payload = head_measured.bytes + 4 * std::uint64_t{start.back()} + tail_measured.bytes;
  CheckpointFrame frame;
  frame.head.produce = [head_payload, header = header_bytes(payload, case_hash)](std::ostream& out) {
    out.write(header.data(), static_cast<std::streamsize>(header.size()));
    head_payload(out);
  };
  frame.head.bytes = kHeaderSize + head_measured.bytes;
  frame.head_crc = measure(frame.head.produce, false).crc;
  frame.tail = {frame.head.bytes + 4 * std::uint64_t{start.back()}, nullptr, tail_measured.bytes, std::move(tail)};
  frame.tail_crc = tail_measured.crc;
  return frame;
}

// Parsed from the file (after the check) through a 1 MiB stream buffer, not a copy of it. The
// neighbour-list entries are read last, after the strategy's block has given the rows this
// process keeps: under MPI each rank reads only its own rows' entries.
void read_checkpoint(const fs::path& file, Simulation& sim, VerletCellStrategy& strategy, VolumeOutputs& outputs,
                     std::uint64_t case_hash, std::uint64_t earlier_hash) {
  const std::uint64_t payload = verified_payload(file, case_hash, earlier_hash);
  std::vector<char> buffer(std::size_t{1} << 20);
  std::ifstream in;
  in.rdbuf()->pubsetbuf(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  in.open(file, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(kHeaderSize));
  try {
    if (!in) throw std::runtime_error("checkpoint is truncated");
    read_value(in, sim.mutable_counters());
    load_particles(in, sim.mutable_particles());
    NeighbourList& list = sim.mutable_neighbour_list();
    const std::uint64_t words = list.load_head(in);
    const std::streamoff entries_at = in.tellg();
    in.seekg(entries_at + std::streamoff{4} * static_cast<std::streamoff>(words));
    strategy.load(in);
    outputs.load(in);  // reads and checks the recorded file sizes; changes nothing yet
    sim.integrator().load(in, sim);  // the integrator's own block, last (empty for the resolved schemes)
    if (!in) throw std::runtime_error("checkpoint is truncated");
    if (in.tellg() != static_cast<std::streamoff>(kHeaderSize + payload))
      throw std::runtime_error("bytes left over after the state");
    in.seekg(entries_at);
    list.load_entries(in, words, strategy.own_rows());
  } catch (const ConfigError&) {  // CheckpointError, CheckpointFilesError
    throw;
  } catch (const std::exception& e) {  // a valid CRC but an inconsistent state: written by another build
    throw CheckpointError(fmt::format("checkpoint '{}' does not match this build of sonodem: {}", file.string(), e.what()));
  }
  outputs.restore_files();  // only now: truncate the outputs to their length at the checkpoint
}

std::uint64_t state_hash(const Simulation& sim) {
  std::ostringstream out(std::ios::binary);
  save_particles(out, sim.particles());
  write_value(out, sim.counters().steps);
  write_value(out, sim.counters().merges);
  return fnv1a_hash(out.str());
}

}  // namespace sonodem
