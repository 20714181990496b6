#include "io/volume_outputs.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

#include "core/serialize.hpp"

namespace sonodem {

namespace fs = std::filesystem;

namespace {
std::int64_t stride_of(double interval_s, double dt) {
  // Clamped before rounding: an interval far beyond the run (1e9 s) must not overflow llround;
  // 1e15 steps is more than any run (kMaxSteps), so it means "t = 0 and the last step only".
  return interval_s > 0.0 ? std::max<std::int64_t>(1, std::llround(std::min(interval_s / dt, 1e15))) : 0;
}
// A row is due when the last step reached or crossed a multiple of the stride (averaged steps
// cover several ticks).
bool due(std::int64_t step, std::int64_t covered, std::int64_t stride, std::int64_t total) {
  return stride > 0 && (step / stride != (step - covered) / stride || step == total);
}
}  // namespace

VolumeOutputs::VolumeOutputs(const CaseDef& def, fs::path dir, double dt, std::int64_t total_steps, std::size_t n0,
                             double r_min, double r_max)
    : dir_(std::move(dir)),
      dt_(dt),
      total_steps_(total_steps),
      row_stride_(stride_of(def.output.interval, dt)),
      hist_stride_(stride_of(def.output.histogram_interval, dt)),
      vtk_stride_(stride_of(def.output.vtk_interval, dt)),
      n0_(n0) {
  // Bins from just below the smallest initial radius to ten times the largest (1000 times the
  // volume: room for agglomerates); larger particles fall in the last bin.
  const auto bins = static_cast<std::size_t>(def.output.histogram_bins);
  const double lo = 0.99 * r_min, hi = 10.0 * r_max;
  for (std::size_t k = 0; k <= bins; ++k) edges_.push_back(lo * std::pow(hi / lo, static_cast<double>(k) / bins));
}

void VolumeOutputs::open_files(bool truncate) {
  fs::create_directories(dir_);
  const auto mode = truncate ? std::ios::out | std::ios::trunc : std::ios::out | std::ios::app;
  series_.open(dir_ / "timeseries.csv", mode);
  distribution_.open(dir_ / "size_distribution.csv", mode);
  if (!series_ || !distribution_) throw std::runtime_error(fmt::format("cannot write in '{}'", dir_.string()));
  if (vtk_stride_ > 0) fs::create_directories(dir_ / "snapshots");
}

void VolumeOutputs::start(const Simulation& sim) {
  if (!writer_) return;
  open_files(true);
  series_ << "t,n,n_over_n0,total_volume,mean_radius,max_radius,merges\n";
  distribution_ << "t,bin,r_lo_m,r_hi_m,count\n";
  snapshot_times_.clear();
  write_row(sim);
  write_distribution(sim);
  if (vtk_stride_ > 0) write_snapshot(sim);
}

void VolumeOutputs::on_step(const Simulation& sim) {
  if (!writer_) return;
  const std::int64_t step = sim.counters().steps, covered = sim.last_step_ticks();
  if (due(step, covered, row_stride_, total_steps_)) write_row(sim);
  if (due(step, covered, hist_stride_, total_steps_)) write_distribution(sim);
  if (due(step, covered, vtk_stride_, total_steps_)) write_snapshot(sim);
}

void VolumeOutputs::write_row(const Simulation& sim) {
  const Particles& p = sim.particles();
  double volume = 0.0, mean_r = 0.0, max_r = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    volume += p.volume(i);
    mean_r += p.radius[i];
    max_r = std::max(max_r, p.radius[i]);
  }
  if (!p.empty()) mean_r /= static_cast<double>(p.size());
  series_ << fmt::format("{:.9g},{},{:.9g},{:.12g},{:.9g},{:.9g},{}\n", sim.time(), p.size(),
                         static_cast<double>(p.size()) / static_cast<double>(n0_), volume, mean_r, max_r,
                         sim.counters().merges);
}

void VolumeOutputs::write_distribution(const Simulation& sim) {
  std::vector<std::size_t> count(edges_.size() - 1, 0);
  for (double r : sim.particles().radius) {
    const auto it = std::upper_bound(edges_.begin(), edges_.end(), r);
    const auto k = static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(it - edges_.begin() - 1, 0, count.size() - 1));
    ++count[k];
  }
  for (std::size_t k = 0; k < count.size(); ++k)
    distribution_ << fmt::format("{:.9g},{},{:.6e},{:.6e},{}\n", sim.time(), k, edges_[k], edges_[k + 1], count[k]);
}

void VolumeOutputs::write_snapshot(const Simulation& sim) {
  const Particles& p = sim.particles();
  const std::size_t index = snapshot_times_.size();
  const fs::path file = dir_ / "snapshots" / fmt::format("particles_{:05d}.vtp", index);
  std::ofstream out(file);
  if (!out) throw std::runtime_error(fmt::format("cannot write '{}'", file.string()));
  const std::size_t n = p.size();
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
      << fmt::format("<PolyData>\n<Piece NumberOfPoints=\"{}\" NumberOfVerts=\"{}\">\n", n, n)
      << "<Points>\n<DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 x = sim.box().wrap(p.position(i));
    out << fmt::format("{:.9g} {:.9g} {:.9g}\n", x.x, x.y, x.z);
  }
  out << "</DataArray>\n</Points>\n<PointData Scalars=\"radius\" Vectors=\"velocity\">\n"
      << "<DataArray type=\"Float64\" Name=\"radius\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out << fmt::format("{:.9g}\n", p.radius[i]);
  out << "</DataArray>\n<DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 v = sim.lab_velocity(i);
    out << fmt::format("{:.9g} {:.9g} {:.9g}\n", v.x, v.y, v.z);
  }
  out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"id\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out << p.id[i] << '\n';
  out << "</DataArray>\n</PointData>\n<Verts>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out << i << '\n';
  out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (std::size_t i = 0; i < n; ++i) out << i + 1 << '\n';
  out << "</DataArray>\n</Verts>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  snapshot_times_.push_back(sim.time());
  write_pvd();
}

void VolumeOutputs::write_pvd() const {
  std::ofstream out(dir_ / "particles.pvd");
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (std::size_t k = 0; k < snapshot_times_.size(); ++k)
    out << fmt::format("<DataSet timestep=\"{:.9g}\" file=\"snapshots/particles_{:05d}.vtp\"/>\n", snapshot_times_[k], k);
  out << "</Collection>\n</VTKFile>\n";
}

void VolumeOutputs::flush() {
  series_.flush();
  distribution_.flush();
}

void VolumeOutputs::save(std::ostream& out) {
  flush();
  if (!series_ || !distribution_)  // a full disk: the checkpoint must not record rows that are not there
    throw std::runtime_error(fmt::format("cannot write the time series in '{}': {}", dir_.string(), std::strerror(errno)));
  write_value(out, static_cast<std::uint64_t>(fs::file_size(dir_ / "timeseries.csv")));
  write_value(out, static_cast<std::uint64_t>(fs::file_size(dir_ / "size_distribution.csv")));
  write_vector(out, snapshot_times_);
}

void VolumeOutputs::load(std::istream& in) {
  read_value(in, pending_series_size_);
  read_value(in, pending_distribution_size_);
  read_vector(in, snapshot_times_);
  // Resuming may only cut rows written after the checkpoint; shorter files were changed since.
  for (const auto& [name, size] : {std::pair{"timeseries.csv", pending_series_size_},
                                   std::pair{"size_distribution.csv", pending_distribution_size_}}) {
    std::error_code ec;
    const auto have = fs::file_size(dir_ / name, ec);
    if (ec || have < size)
      throw CheckpointFilesError(fmt::format("'{}' is {} than at the checkpoint ({} bytes): the run directory was "
                                             "changed since; it cannot be resumed", (dir_ / name).string(),
                                             ec ? "missing or unreadable, not longer" : "shorter", size));
  }
}

void VolumeOutputs::restore_files() {
  if (!writer_) return;
  series_.close();
  distribution_.close();
  // Rows written after the checkpoint are dropped; the resumed run writes them again.
  fs::resize_file(dir_ / "timeseries.csv", pending_series_size_);
  fs::resize_file(dir_ / "size_distribution.csv", pending_distribution_size_);
  open_files(false);
  if (vtk_stride_ > 0) write_pvd();
}

}  // namespace sonodem
