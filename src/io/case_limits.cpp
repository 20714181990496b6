// Cross-key limits: what the program can actually do with a case whose keys are each in range.
// A step count that overflows, a step longer than the run or output that would fill a disk is
// refused here, before anything runs, with the keys, the values and what is accepted.
#include <fmt/format.h>

#include <cmath>

#include "io/case_def.hpp"

namespace sonodem {

namespace {

void check_step_count(const CaseDef& def) {
  const double dt = time_step(def), t_end = def.t_end();
  const std::string step_text =
      fmt::format("dt = 1 / (acoustic.frequency {:g} Hz x integrator.steps_per_period {}) = {:.6g} s",
                  def.acoustic.frequency, def.integrator.steps_per_period, dt);
  if (!(dt <= t_end))
    throw ConfigError(fmt::format("run.t_end = {:g} s is shorter than one time step, {}; accepted run.t_end >= {:.6g} s",
                                  t_end, step_text, dt));
  const double steps = t_end / dt;
  if (!(steps <= kMaxSteps))
    throw ConfigError(fmt::format("run.t_end = {:g} s needs {:.4g} time steps of {}; accepted at most {:g} steps, "
                                  "i.e. run.t_end <= {:.6g} s", t_end, steps, step_text, kMaxSteps, kMaxSteps * dt));
}

// Rows of a periodic output over the run: t_end / interval.
void check_rows(std::string_view key, double interval_s, double t_end_s, double per_row, double max_items,
                std::string_view what) {
  if (interval_s <= 0.0) return;
  const double rows = std::floor(t_end_s / interval_s) + 2.0;  // t = 0 and t_end as well
  if (rows * per_row > max_items)
    throw ConfigError(fmt::format("{} = {:g} s with run.t_end = {:g} s would write {:.4g} {}; accepted at most {:g}, "
                                  "i.e. {} >= {:.6g} s", key, interval_s, t_end_s, rows * per_row, what, max_items, key,
                                  t_end_s * per_row / (max_items - 2.0 * per_row)));
}

}  // namespace

void check_limits(const CaseDef& def) {
  check_step_count(def);
  const double t_end = def.t_end();
  const auto& o = def.output;
  if (def.is_pair()) {
    const double steps = t_end / time_step(def);
    const double rows = steps / static_cast<double>(o.trajectory_stride);
    if (rows > kMaxOutputRows)
      throw ConfigError(fmt::format("output.trajectory_stride = {} with {:.4g} steps would write {:.4g} trajectory "
                                    "rows; accepted at most {:g}, i.e. output.trajectory_stride >= {:.0f}",
                                    o.trajectory_stride, steps, rows, kMaxOutputRows, std::ceil(steps / kMaxOutputRows)));
    return;
  }
  check_rows("output.interval", o.interval, t_end, 1.0, kMaxOutputRows, "time series rows");
  check_rows("output.histogram_interval", o.histogram_interval, t_end, static_cast<double>(o.histogram_bins),
             kMaxOutputRows, "size distribution rows (snapshots x output.histogram_bins)");
  check_rows("output.vtk_interval", o.vtk_interval, t_end, 1.0, kMaxSnapshots, "VTK snapshots");
}

}  // namespace sonodem
