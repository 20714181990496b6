#pragma once
// A volume run in its directory: outputs, progress, periodic and on-signal checkpoints, resume.
// VolumeRun is the run itself, stepped by a driver: run_volume / resume_volume (the command line)
// or the Python module, so that both write the same directories and resume each other's runs.
#include <array>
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

class Comm;
class RankShare;
class SerialComm;

struct VolumeRunOptions {
  std::filesystem::path dir;
  bool quiet = false;
  std::int64_t interrupt_at_step = -1;  // testing: behave as if SIGINT reached the last rank after this step
  // The ranks that run it together (src/parallel/comm.hpp); nullptr: this process alone.
  Comm* comm = nullptr;
  std::array<int, 3> bricks{0, 0, 0};  // brick grid for the ranks; zeros: chosen from the rank count
  // Resuming: continue to this run.t_end [s] (as written, validated as the key) instead of the
  // case's, so that a finished run can be extended; case.toml is rewritten with it. "": the case's.
  std::string t_end{};
};

class VolumeRun {
 public:
  // A fresh run in dir: writes case.toml, removes an earlier checkpoint and snapshots, writes
  // the t = 0 rows.
  static std::unique_ptr<VolumeRun> start(const CaseDef& def, const std::filesystem::path& dir);
  // Continues the run in dir from its checkpoint.bin; def is the run's own case.toml; t_end: see
  // VolumeRunOptions.
  static std::unique_ptr<VolumeRun> resume(const CaseDef& def, const std::filesystem::path& dir,
                                           const std::string& t_end = "");
  // The same on the ranks of opt.comm (every rank calls it; rank 0 writes the files).
  static std::unique_ptr<VolumeRun> start_ranks(const CaseDef& def, const VolumeRunOptions& opt);
  static std::unique_ptr<VolumeRun> resume_ranks(const CaseDef& def, const VolumeRunOptions& opt);
  ~VolumeRun();

  // One step; in one process, writes a checkpoint when run.checkpoint_every seconds of wall time
  // have passed (several ranks decide that together: see checkpoint_due).
  void step();
  bool checkpoint_due() const;  // run.checkpoint_every has passed since the last checkpoint
  void checkpoint_done() { last_checkpoint_ = std::chrono::steady_clock::now(); }
  bool complete() const { return sim_.counters().steps >= total_steps_; }
  void checkpoint();                         // dir/checkpoint.bin (collective on several ranks)
  void write_info(const std::string& status);  // dir/run.json
  void flush() { outputs_->flush(); }          // the output files up to date on disk

  const CaseDef& def() const { return def_; }
  const std::filesystem::path& dir() const { return dir_; }
  const Simulation& sim() const { return sim_; }
  std::int64_t total_steps() const { return total_steps_; }  // the step count at run.t_end
  Comm& comm() { return *comm_; }
  const RankShare* share() const { return share_.get(); }

 private:
  VolumeRun(const CaseDef& def, const VolumeRunOptions& opt);
  VerletCellStrategy& strategy() { return static_cast<VerletCellStrategy&>(sim_.neighbour_strategy()); }

  CaseDef def_;
  std::filesystem::path dir_;
  std::string case_text_;  // resolved case.toml
  // What a checkpoint belongs to: the hash of the resolved case without run.t_end, which does not
  // change the run's path up to a time before it (a run can be extended).
  std::uint64_t case_hash_;
  Simulation sim_;
  std::int64_t total_steps_;
  std::unique_ptr<VolumeOutputs> outputs_;
  RunInfo info_;
  std::chrono::steady_clock::time_point last_checkpoint_;
  std::unique_ptr<SerialComm> serial_;  // when no communicator is given
  Comm* comm_;
  std::unique_ptr<RankShare> share_;    // several ranks only
};

// Exit status: 0 when complete, 130 after SIGINT, 143 after SIGTERM (checkpoint written).
int run_volume(const CaseDef& def, const VolumeRunOptions& opt);
// Continues the run in opt.dir from its checkpoint.bin; def is the run's own case.toml.
int resume_volume(const CaseDef& def, const VolumeRunOptions& opt);

}  // namespace sonodem
