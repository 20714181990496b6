#pragma once
// A volume run in its directory: outputs, progress, periodic and on-signal checkpoints, resume.
#include <cstdint>
#include <filesystem>

#include "io/case_def.hpp"

namespace sonodem {

struct VolumeRunOptions {
  std::filesystem::path dir;
  bool quiet = false;
  std::int64_t interrupt_at_step = -1;  // testing: behave as if SIGINT arrived after this step
};

// Exit status: 0 when complete, 130 after SIGINT, 143 after SIGTERM (checkpoint written).
int run_volume(const CaseDef& def, const VolumeRunOptions& opt);
// Continues the run in opt.dir from its checkpoint.bin; def is the run's own case.toml.
int resume_volume(const CaseDef& def, const VolumeRunOptions& opt);

}  // namespace sonodem
