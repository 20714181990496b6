#include "cases/volume_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <ctime>
#include <fstream>

#include "cases/volume.hpp"
#include "core/verlet_list.hpp"
#include "io/checkpoint.hpp"
#include "io/progress.hpp"
#include "io/run_info.hpp"
#include "io/volume_outputs.hpp"
#include "parallel/rank_share.hpp"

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

struct VolumeRun {
  CaseDef def;
  fs::path dir;
  std::string case_text;  // resolved case.toml
  Simulation sim;
  std::int64_t total_steps;
  std::unique_ptr<VolumeOutputs> outputs;
  RunInfo info;
  SerialComm serial;
  Comm& comm;
  std::unique_ptr<RankShare> share;  // several ranks only

  VolumeRun(const CaseDef& d, fs::path out, const VolumeRunOptions& opt)
      : def(d), dir(std::move(out)), case_text(resolved_case_toml(d)), sim(make_volume_simulation(d)),
        total_steps(static_cast<std::int64_t>(std::ceil(d.t_end() / sim.dt() - 1e-9))),
        comm(opt.comm ? *opt.comm : serial) {
    const auto& r = sim.particles().radius;
    outputs = std::make_unique<VolumeOutputs>(def, dir, sim.dt(), total_steps, sim.particles().size(),
                                              *std::min_element(r.begin(), r.end()), *std::max_element(r.begin(), r.end()));
    outputs->set_writer(comm.root());
    sim.add_observer(outputs.get());
    const VolumeGeometry g = volume_geometry(def);
    if (comm.size() > 1) {
      share = std::make_unique<RankShare>(comm, Domain(comm.size(), g.edge_m, opt.bricks), strategy());
      sim.set_work_share(share.get());
    }
    info.derived = {{"box_edge_m", g.edge_m},
                    {"wake_cutoff_m", g.cutoff_m},
                    {"verlet_skin_m", g.skin_m},
                    {"dt_s", sim.dt()},
                    {"total_steps", static_cast<double>(total_steps)},
                    {"u0_m_s", sim.physics().field.params().u0_m_s},
                    {"n0", static_cast<double>(sim.particles().size())},
                    {"mpi_ranks", static_cast<double>(comm.size())}};
  }
  VerletCellStrategy& strategy() { return static_cast<VerletCellStrategy&>(sim.neighbour_strategy()); }
  std::uint64_t case_hash() const { return fnv1a_hash(case_text); }
  // Collective: rank 0 writes one file with the whole state, as one process would.
  void checkpoint() {
    const fs::path file = dir / "checkpoint.bin";
    if (!share) return write_checkpoint(file, sim, strategy(), *outputs, case_hash());
    GatheredLists full = gather_lists(comm, sim.neighbour_list(), strategy());
    if (comm.root()) {
      std::swap(full.list, sim.mutable_neighbour_list());
      std::swap(full.contacts, strategy().mutable_contacts());
      write_checkpoint(file, sim, strategy(), *outputs, case_hash());
      std::swap(full.list, sim.mutable_neighbour_list());
      std::swap(full.contacts, strategy().mutable_contacts());
    }
    comm.barrier();  // the file is complete before any rank goes on (or exits)
  }
  void restore() {
    read_checkpoint(dir / "checkpoint.bin", sim, strategy(), *outputs, case_hash());
    if (share) strategy().localize(sim.mutable_neighbour_list());
  }
  void write_info(const std::string& status) {
    info.status = status;
    if (comm.root()) write_run_json(dir / "run.json", def, info);
  }
};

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
  Simulation& sim = run.sim;
  const std::size_t n0 = static_cast<std::size_t>(run.def.volume.count);
  Comm& comm = run.comm;
  const bool quiet = opt.quiet || !comm.root();
  Progress progress(quiet, run.def.t_end(), run.total_steps);
  const auto start = std::chrono::steady_clock::now();
  auto last_checkpoint = start;
  const std::int64_t first_step = sim.counters().steps;
  const std::uint64_t first_pairs = sim.counters().pair_evaluations;
  const std::uint64_t first_bytes = comm.bytes_sent;
  const std::clock_t first_cpu = std::clock();  // this process's CPU time (all its threads)
  run.write_info("running");
  while (sim.counters().steps < run.total_steps) {
    sim.step();
    const std::int64_t step = sim.counters().steps;
    progress.update(step, sim.time(), sim.particles().size(), n0);
    if (step == opt.interrupt_at_step && comm.rank() == comm.size() - 1) g_signal = SIGINT;
    // A signal that reached any rank stops them all at the same step; rank 0's clock decides the
    // periodic checkpoints (one collective call for both).
    const auto now = std::chrono::steady_clock::now();
    const bool due = std::chrono::duration<double>(now - last_checkpoint).count() >= run.def.run.checkpoint_every;
    int flags[2] = {static_cast<int>(g_signal), comm.root() && due ? 1 : 0};
    comm.max(flags, 2);
    const int sig = flags[0];
    if (sig != 0) {
      progress.finish();
      run.checkpoint();
      run.write_info("interrupted");
      if (comm.root())
        fmt::print(stderr, "sonodem: {} at t = {:.6g} s (step {}): checkpoint written; continue with `sonodem resume {}`\n",
                   sig == SIGINT ? "interrupted" : "terminated", sim.time(), step, run.dir.string());
      return 128 + sig;
    }
    if (flags[1] != 0) {
      run.checkpoint();
      last_checkpoint = now;
    }
  }
  progress.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::uint64_t loop_bytes = comm.sum(comm.bytes_sent - first_bytes);  // all ranks
  // CPU time of the loop [ms], largest and summed over the ranks: on a shared machine the wall
  // time says more about the other users than about the program.
  const auto cpu_ms = static_cast<int>(1e3 * static_cast<double>(std::clock() - first_cpu) / CLOCKS_PER_SEC);
  const int cpu_max_ms = comm.max(cpu_ms);
  const std::uint64_t cpu_sum_ms = comm.sum(static_cast<std::uint64_t>(cpu_ms));
  run.checkpoint();
  run.write_info("complete");
  const std::int64_t steps_run = sim.counters().steps - first_step;
  if (!quiet) {
    print_timing(sim, wall, steps_run, sim.counters().pair_evaluations - first_pairs, sim.particles().size());
    fmt::print(stderr, "loop CPU time: {:.2f} s on the busiest rank, {:.2f} s over all {} rank(s)\n", cpu_max_ms * 1e-3,
               static_cast<double>(cpu_sum_ms) * 1e-3, comm.size());
    if (comm.size() > 1)
      fmt::print(stderr, "MPI: {} ranks ({}); {:.4g} bytes sent per step by all ranks together\n", comm.size(),
                 run.share->domain().describe(), static_cast<double>(loop_bytes) / static_cast<double>(std::max<std::int64_t>(1, steps_run)));
  }
  if (comm.root())
    fmt::print("t = {:g} s: N/N0 = {:.4f} ({} of {} particles, {} merges); outputs in {}\n", sim.time(),
             static_cast<double>(sim.particles().size()) / static_cast<double>(n0), sim.particles().size(), n0,
             sim.counters().merges, run.dir.string());
  return 0;
}

}  // namespace

int run_volume(const CaseDef& def, const VolumeRunOptions& opt) {
  VolumeRun run(def, opt.dir, opt);
  if (run.comm.root()) {
    fs::create_directories(opt.dir);
    std::ofstream(opt.dir / "case.toml") << run.case_text;
    fs::remove(opt.dir / "checkpoint.bin");  // a fresh run: nothing of an earlier one is kept
    fs::remove_all(opt.dir / "snapshots");
    if (run.share && !opt.quiet)
      fmt::print(stderr, "{} ranks: {}\n", run.comm.size(), run.share->domain().describe());
  }
  run.outputs->start(run.sim);
  return drive(run, opt);
}

int resume_volume(const CaseDef& def, const VolumeRunOptions& opt) {
  VolumeRun run(def, opt.dir, opt);
  run.restore();
  if (run.sim.counters().steps >= run.total_steps) {
    if (run.comm.root())
      fmt::print("the run in {} is already complete (t = {:g} s)\n", opt.dir.string(), run.sim.time());
    return 0;
  }
  if (!opt.quiet && run.comm.root())
    fmt::print(stderr, "resuming {} at t = {:.6g} s (step {})\n", opt.dir.string(), run.sim.time(), run.sim.counters().steps);
  return drive(run, opt);
}

}  // namespace sonodem
