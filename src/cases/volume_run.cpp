#include "cases/volume_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <fstream>

#include "cases/volume.hpp"
#include "core/verlet_list.hpp"
#include "io/checkpoint.hpp"
#include "io/progress.hpp"
#include "io/run_info.hpp"
#include "io/volume_outputs.hpp"

namespace sonodem {

namespace fs = std::filesystem;

namespace {

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int s) { g_signal = s; }

class SignalGuard {  // installs the handlers for the duration of a run
 public:
  SignalGuard() {
    g_signal = 0;
    previous_int_ = std::signal(SIGINT, on_signal);
    previous_term_ = std::signal(SIGTERM, on_signal);
  }
  ~SignalGuard() {
    std::signal(SIGINT, previous_int_);
    std::signal(SIGTERM, previous_term_);
  }

 private:
  void (*previous_int_)(int);
  void (*previous_term_)(int);
};

}  // namespace

VolumeRun::VolumeRun(const CaseDef& d, fs::path out)
    : def_(d), dir_(std::move(out)), case_text_(resolved_case_toml(d)), sim_(make_volume_simulation(d)),
      total_steps_(static_cast<std::int64_t>(std::ceil(d.t_end() / sim_.dt() - 1e-9))),
      last_checkpoint_(std::chrono::steady_clock::now()) {
  sim_.set_tick_limit(total_steps_);
  const auto& r = sim_.particles().radius;
  outputs_ = std::make_unique<VolumeOutputs>(def_, dir_, sim_.dt(), total_steps_, sim_.particles().size(),
                                             *std::min_element(r.begin(), r.end()), *std::max_element(r.begin(), r.end()));
  sim_.add_observer(outputs_.get());
  const VolumeGeometry g = volume_geometry(def_);
  info_.derived = {{"box_edge_m", g.edge_m},
                   {"wake_cutoff_m", g.cutoff_m},
                   {"verlet_skin_m", g.skin_m},
                   {"dt_s", sim_.dt()},
                   {"total_steps", static_cast<double>(total_steps_)},
                   {"u0_m_s", sim_.physics().field.params().u0_m_s},
                   {"n0", static_cast<double>(sim_.particles().size())}};
}

std::unique_ptr<VolumeRun> VolumeRun::start(const CaseDef& def, const fs::path& dir) {
  std::unique_ptr<VolumeRun> run(new VolumeRun(def, dir));
  fs::create_directories(dir);
  std::ofstream(dir / "case.toml") << run->case_text_;
  fs::remove(dir / "checkpoint.bin");  // a fresh run: nothing of an earlier one is kept
  fs::remove_all(dir / "snapshots");
  run->outputs_->start(run->sim_);
  return run;
}

std::unique_ptr<VolumeRun> VolumeRun::resume(const CaseDef& def, const fs::path& dir) {
  std::unique_ptr<VolumeRun> run(new VolumeRun(def, dir));
  read_checkpoint(dir / "checkpoint.bin", run->sim_, run->strategy(), *run->outputs_, fnv1a_hash(run->case_text_));
  return run;
}

void VolumeRun::step() {
  sim_.step();
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - last_checkpoint_).count() >= def_.run.checkpoint_every) {
    checkpoint();
    // Counted from the end of the write: a slow disk must not turn every step into a checkpoint.
    last_checkpoint_ = std::chrono::steady_clock::now();
  }
}

void VolumeRun::checkpoint() {
  write_checkpoint(dir_ / "checkpoint.bin", sim_, strategy(), *outputs_, fnv1a_hash(case_text_));
}

void VolumeRun::write_info(const std::string& status) {
  info_.status = status;
  write_run_json(dir_ / "run.json", def_, info_);
}

namespace {

// Rates over this process's part of the run (a resumed run's counters include earlier parts).
void print_timing(const Simulation& sim, double wall_s, std::int64_t steps_run, std::uint64_t pairs_run, std::size_t n) {
  const auto& t = sim.phase_times();
  double sum = 0.0;
  for (double s : t.seconds) sum += s;
  fmt::print(stderr, "\nLoop time {:.2f} s for {} steps with {} particles at the end\n", wall_s, steps_run, n);
  fmt::print(stderr, "{:<12} {:>10} {:>7}\n", "phase", "time [s]", "%");
  for (int k = 0; k < PhaseTimes::count; ++k)
    fmt::print(stderr, "{:<12} {:>10.2f} {:>6.1f}%\n", PhaseTimes::name(k), t.seconds[k], 100 * t.seconds[k] / std::max(sum, 1e-300));
  fmt::print(stderr, "{:<12} {:>10.2f} {:>6.1f}%\n", "other", std::max(0.0, wall_s - sum),
             100 * std::max(0.0, wall_s - sum) / std::max(wall_s, 1e-300));
  fmt::print(stderr, "wake pair evaluations: {:.3e} in this run ({:.3e} per second of loop time)\n",
             static_cast<double>(pairs_run), static_cast<double>(pairs_run) / std::max(wall_s, 1e-300));
  const NeighbourList& nl = sim.neighbour_list();
  fmt::print(stderr, "neighbour-list builds: {}; list now {} partners ({:.1f} per particle)\n",
             sim.counters().neighbour_builds, nl.entries(),
             static_cast<double>(nl.entries()) / static_cast<double>(std::max<std::size_t>(1, sim.particles().size())));
}

int drive(VolumeRun& run, const VolumeRunOptions& opt) {
  SignalGuard guard;
  const Simulation& sim = run.sim();
  const std::size_t n0 = static_cast<std::size_t>(run.def().volume.count);
  Progress progress(opt.quiet, run.def().t_end(), run.total_steps());
  const auto start = std::chrono::steady_clock::now();
  const std::int64_t first_step = sim.counters().steps;
  const std::uint64_t first_pairs = sim.counters().pair_evaluations;
  run.write_info("running");
  while (!run.complete()) {
    run.step();
    const std::int64_t step = sim.counters().steps;
    progress.update(step, sim.time(), sim.particles().size(), n0);
    // Averaged steps cover several ticks: the interruption is due when a step reaches or passes it.
    if (opt.interrupt_at_step >= 0 && step >= opt.interrupt_at_step && step - sim.last_step_ticks() < opt.interrupt_at_step)
      g_signal = SIGINT;
    if (g_signal != 0) {
      const int sig = g_signal;
      progress.finish();
      run.checkpoint();
      run.write_info("interrupted");
      fmt::print(stderr, "sonodem: {} at t = {:.6g} s (step {}): checkpoint written; continue with `sonodem resume {}`\n",
                 sig == SIGINT ? "interrupted" : "terminated", sim.time(), step, run.dir().string());
      return 128 + sig;
    }
  }
  progress.finish();
  run.checkpoint();
  run.write_info("complete");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!opt.quiet)
    print_timing(sim, wall, sim.counters().steps - first_step, sim.counters().pair_evaluations - first_pairs,
                 sim.particles().size());
  fmt::print("t = {:g} s: N/N0 = {:.4f} ({} of {} particles, {} merges); outputs in {}\n", sim.time(),
             static_cast<double>(sim.particles().size()) / static_cast<double>(n0), sim.particles().size(), n0,
             sim.counters().merges, run.dir().string());
  return 0;
}

}  // namespace

int run_volume(const CaseDef& def, const VolumeRunOptions& opt) {
  const auto run = VolumeRun::start(def, opt.dir);
  return drive(*run, opt);
}

int resume_volume(const CaseDef& def, const VolumeRunOptions& opt) {
  const auto run = VolumeRun::resume(def, opt.dir);
  if (run->complete()) {
    fmt::print("the run in {} is already complete (t = {:g} s)\n", opt.dir.string(), run->sim().time());
    return 0;
  }
  if (!opt.quiet)
    fmt::print(stderr, "resuming {} at t = {:.6g} s (step {})\n", opt.dir.string(), run->sim().time(),
               run->sim().counters().steps);
  return drive(*run, opt);
}

}  // namespace sonodem
