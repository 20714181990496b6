#pragma once
// The outputs of a volume run, in its directory (one observer of the simulation loop):
//   timeseries.csv         t, n, n_over_n0, total_volume, mean_radius, max_radius, merges
//   size_distribution.csv  t, bin, r_lo_m, r_hi_m, count (logarithmic radius bins)
//   snapshots/*.vtp + particles.pvd   VTK PolyData for ParaView (positions, radius, velocity, id)
// Rows are written at whole multiples of the intervals (in steps) and at the last step; the state
// saved in checkpoints lets a resumed run replace, not duplicate, rows written after it.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iosfwd>
#include <vector>

#include "core/simulation.hpp"
#include "io/case_def.hpp"

namespace sonodem {

class VolumeOutputs final : public Observer {
 public:
  // total_steps: the step count at run.t_end; n0: the initial particle count.
  VolumeOutputs(const CaseDef& def, std::filesystem::path dir, double dt, std::int64_t total_steps, std::size_t n0,
                double r_min, double r_max);

  void start(const Simulation& sim);  // a fresh run: truncates the files, writes the t = 0 rows
  void on_step(const Simulation& sim) override;

  void flush();                  // the files up to date on disk
  void save(std::ostream& out);  // flushes, records file sizes; throws when the files could not be written
  void load(std::istream& in);   // reads the recorded sizes and checks the files against them
  void restore_files();          // after load: truncates the files to the recorded sizes
  const std::vector<double>& bin_edges() const { return edges_; }
  // Off on every MPI rank but the first: the outputs are followed but no file is touched.
  void set_writer(bool on) { writer_ = on; }

 private:
  void write_row(const Simulation& sim);
  void write_distribution(const Simulation& sim);
  void write_snapshot(const Simulation& sim);
  void write_pvd() const;
  void open_files(bool truncate);

  std::filesystem::path dir_;
  double dt_;
  std::int64_t total_steps_, row_stride_, hist_stride_, vtk_stride_;
  std::size_t n0_;
  std::vector<double> edges_;  // radius bin edges [m]
  std::ofstream series_, distribution_;
  std::vector<double> snapshot_times_;
  std::uint64_t pending_series_size_ = 0, pending_distribution_size_ = 0;
  bool writer_ = true;  // false on MPI ranks other than 0: they write no files
};

// The output files do not match a checkpoint (shorter or missing): bad input to resume (exit 2).
struct CheckpointFilesError : ConfigError {
  using ConfigError::ConfigError;
};

}  // namespace sonodem
