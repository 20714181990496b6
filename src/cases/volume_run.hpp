#pragma once
// A volume run in its directory: outputs, progress, periodic and on-signal checkpoints, resume.
// VolumeRun is the run itself, stepped by a driver: run_volume / resume_volume (the command line)
// or the Python module, so that both write the same directories and resume each other's runs.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "core/simulation.hpp"
#include "core/verlet_list.hpp"
#include "io/case_def.hpp"
#include "io/run_info.hpp"
#include "io/volume_outputs.hpp"

namespace sonodem {

struct VolumeRunOptions {
  std::filesystem::path dir;
  bool quiet = false;
  std::int64_t interrupt_at_step = -1;  // testing: behave as if SIGINT arrived after this step
};

class VolumeRun {
 public:
  // A fresh run in dir: writes case.toml, removes an earlier checkpoint and snapshots, writes
  // the t = 0 rows.
  static std::unique_ptr<VolumeRun> start(const CaseDef& def, const std::filesystem::path& dir);
  // Continues the run in dir from its checkpoint.bin; def is the run's own case.toml.
  static std::unique_ptr<VolumeRun> resume(const CaseDef& def, const std::filesystem::path& dir);

  // One step; writes a checkpoint when run.checkpoint_every seconds of wall time have passed.
  void step();
  bool complete() const { return sim_.counters().steps >= total_steps_; }
  void checkpoint();                         // dir/checkpoint.bin
  void write_info(const std::string& status);  // dir/run.json
  void flush() { outputs_->flush(); }          // the output files up to date on disk

  const CaseDef& def() const { return def_; }
  const std::filesystem::path& dir() const { return dir_; }
  const Simulation& sim() const { return sim_; }
  std::int64_t total_steps() const { return total_steps_; }  // the step count at run.t_end

 private:
  VolumeRun(const CaseDef& def, std::filesystem::path dir);
  VerletCellStrategy& strategy() { return static_cast<VerletCellStrategy&>(sim_.neighbour_strategy()); }

  CaseDef def_;
  std::filesystem::path dir_;
  std::string case_text_;  // resolved case.toml
  Simulation sim_;
  std::int64_t total_steps_;
  std::unique_ptr<VolumeOutputs> outputs_;
  RunInfo info_;
  std::chrono::steady_clock::time_point last_checkpoint_;
};

// Exit status: 0 when complete, 130 after SIGINT, 143 after SIGTERM (checkpoint written).
int run_volume(const CaseDef& def, const VolumeRunOptions& opt);
// Continues the run in opt.dir from its checkpoint.bin; def is the run's own case.toml.
int resume_volume(const CaseDef& def, const VolumeRunOptions& opt);

}  // namespace sonodem
