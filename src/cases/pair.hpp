#pragma once
// The two-particle agglomeration experiment (docs/model.md section 9).
#include <cstdint>
#include <functional>
#include <optional>

#include "core/simulation.hpp"
#include "io/case_def.hpp"

namespace sonodem {

struct PairResult {
  bool agglomerated = false;
  double t_agg_s = 0.0;           // end of the step of first contact [s]; meaningful when agglomerated
  std::int64_t steps = 0;
  double final_separation_m = 0.0;  // when not agglomerated
};

struct TrajectorySample {
  double t;            // [s]
  Vec3 x1, x2;         // positions [m]
  double separation;   // |x2 - x1| [m]
  double angle_deg;    // atan2(dz, dx) of x2 - x1 [deg]
};

Simulation make_pair_simulation(const CaseDef& def);

// Runs until first contact or t_end. sample (optional) is called at t = 0 and every
// output.trajectory_stride steps, and at the last step.
PairResult run_pair(const CaseDef& def, const std::function<void(const TrajectorySample&)>& sample = {});

}  // namespace sonodem
