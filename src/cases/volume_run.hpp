#pragma once
// A volume run in its directory: outputs, progress, periodic and on-signal checkpoints, resume.
#include <array>
#include <cstdint>
#include <filesystem>

#include "io/case_def.hpp"

namespace sonodem {

class Comm;

struct VolumeRunOptions {
  std::filesystem::path dir;
  bool quiet = false;
  std::int64_t interrupt_at_step = -1;  // testing: behave as if SIGINT reached the last rank after this step
  // The ranks that run it together (src/parallel/comm.hpp); nullptr: this process alone.
  Comm* comm = nullptr;
  std::array<int, 3> bricks{0, 0, 0};  // brick grid for the ranks; zeros: chosen from the rank count
};

// Exit status: 0 when complete, 130 after SIGINT, 143 after SIGTERM (checkpoint written).
int run_volume(const CaseDef& def, const VolumeRunOptions& opt);
// Continues the run in opt.dir from its checkpoint.bin; def is the run's own case.toml.
int resume_volume(const CaseDef& def, const VolumeRunOptions& opt);

}  // namespace sonodem
