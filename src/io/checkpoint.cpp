#include "io/checkpoint.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cstring>
#include <fstream>
#include <sstream>

#include "core/serialize.hpp"

namespace sonodem {

namespace fs = std::filesystem;

namespace {
constexpr char kMagic[16] = "SONODEM-CKPT-01";

void save_particles(std::ostream& out, const Particles& p) {
  for (const auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.radius, &p.density}) write_vector(out, *v);
  write_vector(out, p.id);
}
void load_particles(std::istream& in, Particles& p) {
  for (auto* v : {&p.x, &p.y, &p.z, &p.vx, &p.vy, &p.vz, &p.radius, &p.density}) read_vector(in, *v);
  read_vector(in, p.id);
}

void write_file_atomically(const fs::path& file, const std::string& bytes) {
  const fs::path tmp = file.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error(fmt::format("cannot write checkpoint '{}': {}", tmp.string(), std::strerror(errno)));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (w <= 0) {
      ::close(fd);
      throw std::runtime_error(fmt::format("cannot write checkpoint '{}': {}", tmp.string(), std::strerror(errno)));
    }
    done += static_cast<std::size_t>(w);
  }
  ::fsync(fd);
  ::close(fd);
  fs::rename(tmp, file);  // atomic on POSIX file systems
}
}  // namespace

std::uint64_t fnv1a_hash(std::string_view text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

void write_checkpoint(const fs::path& file, const Simulation& sim, const VerletCellStrategy& strategy,
                      VolumeOutputs& outputs, std::uint64_t case_hash) {
  std::ostringstream out(std::ios::binary);
  out.write(kMagic, sizeof kMagic);
  write_value(out, case_hash);
  write_value(out, sim.counters());
  save_particles(out, sim.particles());
  sim.neighbour_list().save(out);
  strategy.save(out);
  outputs.save(out);
  // The integrator's own block, last (empty for the resolved schemes).
  sim.integrator().save(out, sim);
  write_file_atomically(file, out.str());
}

void read_checkpoint(const fs::path& file, Simulation& sim, VerletCellStrategy& strategy, VolumeOutputs& outputs,
                     std::uint64_t case_hash) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(fmt::format("no checkpoint '{}'", file.string()));
  char magic[sizeof kMagic];
  in.read(magic, sizeof magic);
  if (!in || std::memcmp(magic, kMagic, sizeof magic) != 0)
    throw std::runtime_error(fmt::format("'{}' is not a sonodem checkpoint", file.string()));
  std::uint64_t hash = 0;
  read_value(in, hash);
  if (hash != case_hash)
    throw std::runtime_error(fmt::format("checkpoint '{}' belongs to another case than case.toml", file.string()));
  read_value(in, sim.mutable_counters());
  load_particles(in, sim.mutable_particles());
  sim.mutable_neighbour_list().load(in);
  strategy.load(in);
  outputs.load(in);
  sim.integrator().load(in, sim);
}

std::uint64_t state_hash(const Simulation& sim) {
  std::ostringstream out(std::ios::binary);
  save_particles(out, sim.particles());
  write_value(out, sim.counters().steps);
  write_value(out, sim.counters().merges);
  return fnv1a_hash(out.str());
}

}  // namespace sonodem
