#include "cases/volume_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <climits>
#include <csignal>
#include <ctime>
#include <fstream>

#include <sys/resource.h>

#include "cases/volume.hpp"
#include "core/verlet_list.hpp"
#include "io/checkpoint.hpp"
#include "io/progress.hpp"
#include "io/run_info.hpp"
#include "io/volume_outputs.hpp"
#include "parallel/rank_checkpoint.hpp"
#include "parallel/rank_share.hpp"

namespace sonodem {

namespace fs = std::filesystem;

namespace {

std::uint64_t case_hash_without_t_end(CaseDef def) {
  def.run.t_end.reset();
  return fnv1a_hash(resolved_case_toml(def));
}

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

VolumeRun::VolumeRun(const CaseDef& d, const VolumeRunOptions& opt)
    : def_(d), dir_(opt.dir), case_text_(resolved_case_toml(d)), case_hash_(case_hash_without_t_end(d)),
      sim_(make_volume_simulation(d)),
      total_steps_(static_cast<std::int64_t>(std::ceil(d.t_end() / sim_.dt() - 1e-9))),
      last_checkpoint_(std::chrono::steady_clock::now()),
      serial_(opt.comm ? nullptr : std::make_unique<SerialComm>()),
      comm_(opt.comm ? opt.comm : serial_.get()) {
  sim_.set_tick_limit(total_steps_);
  const auto& r = sim_.particles().radius;
  outputs_ = std::make_unique<VolumeOutputs>(def_, dir_, sim_.dt(), total_steps_, sim_.particles().size(),
                                             *std::min_element(r.begin(), r.end()), *std::max_element(r.begin(), r.end()));
  outputs_->set_writer(comm_->root());
  sim_.add_observer(outputs_.get());
  const VolumeGeometry g = volume_geometry(def_);
  if (comm_->size() > 1) {
    share_ = std::make_unique<RankShare>(*comm_, Domain(comm_->size(), g.edge_m, opt.bricks), strategy());
    sim_.set_work_share(share_.get());
  }
  info_.derived = {{"box_edge_m", g.edge_m},
                   {"wake_cutoff_m", g.cutoff_m},
                   {"verlet_skin_m", g.skin_m},
                   {"dt_s", sim_.dt()},
                   {"total_steps", static_cast<double>(total_steps_)},
                   {"u0_m_s", sim_.physics().field.params().u0_m_s},
                   {"n0", static_cast<double>(sim_.particles().size())},
                   {"mpi_ranks", static_cast<double>(comm_->size())}};
}

VolumeRun::~VolumeRun() = default;

std::unique_ptr<VolumeRun> VolumeRun::start(const CaseDef& def, const fs::path& dir) {
  VolumeRunOptions opt;
  opt.dir = dir;
  return start_ranks(def, opt);
}

std::unique_ptr<VolumeRun> VolumeRun::resume(const CaseDef& def, const fs::path& dir, const std::string& t_end) {
  VolumeRunOptions opt;
  opt.dir = dir;
  opt.t_end = t_end;
  return resume_ranks(def, opt);
}

std::unique_ptr<VolumeRun> VolumeRun::start_ranks(const CaseDef& def, const VolumeRunOptions& opt) {
  std::unique_ptr<VolumeRun> run(new VolumeRun(def, opt));
  if (run->comm_->root()) {
    fs::create_directories(opt.dir);
    std::ofstream(opt.dir / "case.toml") << run->case_text_;
    fs::remove(opt.dir / "checkpoint.bin");  // a fresh run: nothing of an earlier one is kept
    fs::remove_all(opt.dir / "snapshots");
  }
  run->outputs_->start(run->sim_);
  return run;
}

std::unique_ptr<VolumeRun> VolumeRun::resume_ranks(const CaseDef& def, const VolumeRunOptions& opt) {
  CaseDef extended = def;
  if (!opt.t_end.empty()) {
    try {
      apply_override(extended, "run.t_end=" + opt.t_end);
      validate(extended);
    } catch (const ConfigError& e) {
      throw ConfigError(fmt::format("--t-end: {}", e.what()));
    }
  }
  std::unique_ptr<VolumeRun> run(new VolumeRun(extended, opt));
  // Checkpoints written before the hash left out run.t_end hold that of the whole case.toml.
  read_checkpoint(opt.dir / "checkpoint.bin", run->sim_, run->strategy(), *run->outputs_, run->case_hash_,
                  fnv1a_hash(resolved_case_toml(def)));
  if (run->share_) run->strategy().keep_own_contacts();
  if (opt.t_end.empty()) return run;
  const double t = run->sim_.time(), ticks = static_cast<double>(run->sim_.counters().steps);
  if (static_cast<double>(run->total_steps_) < ticks)
    throw ConfigError(fmt::format("--t-end = {} s: the run in '{}' is at t = {:.9g} s already; accepted: at least that",
                                  opt.t_end, opt.dir.string(), t));
  if (run->comm_->root()) {  // atomically: the checkpoint matches either text
    const fs::path tmp = opt.dir / "case.toml.tmp";
    std::ofstream out(tmp);
    out << run->case_text_;
    out.close();
    if (!out) {
      fs::remove(tmp);
      throw std::runtime_error(fmt::format("cannot write '{}': case.toml is left as it was", tmp.string()));
    }
    fs::rename(tmp, opt.dir / "case.toml");
  }
  return run;
}

bool VolumeRun::checkpoint_due() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - last_checkpoint_).count() >=
         def_.run.checkpoint_every;
}

void VolumeRun::step() {
  sim_.step();
  if (comm_->size() == 1 && checkpoint_due()) {
    checkpoint();
    // Counted from the end of the write: a slow disk must not turn every step into a checkpoint.
    checkpoint_done();
  }
}

// Collective on several ranks: they write one file with the whole state together, the file one
// process would write.
void VolumeRun::checkpoint() {
  const fs::path file = dir_ / "checkpoint.bin";
  if (!share_) return write_checkpoint(file, sim_, strategy(), *outputs_, case_hash_);
  write_rank_checkpoint(file, sim_, strategy(), *outputs_, case_hash_, *comm_);
}

void VolumeRun::write_info(const std::string& status) {
  info_.status = status;
  if (comm_->root()) write_run_json(dir_ / "run.json", def_, info_);
}

namespace {

// Rates over this process's part of the run (a resumed run's counters include earlier parts).
void print_timing(const Simulation& sim, double wall_s, std::int64_t steps_run, std::uint64_t pairs_run, std::size_t n,
                  bool one_process) {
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
  const auto* verlet = dynamic_cast<const VerletCellStrategy*>(&sim.neighbour_strategy());
  fmt::print(stderr, "neighbour-list builds: {}{}; list now {} partners ({:.1f} per particle)\n",
             sim.counters().neighbour_builds,
             verlet ? fmt::format(" (and {} rows renewed in this run instead)", verlet->renewals()) : "", nl.entries(),
             static_cast<double>(nl.entries()) / static_cast<double>(std::max<std::size_t>(1, sim.particles().size())));
  // Under MPI the integrator's view is its own rows'.
  if (const std::string s = sim.integrator().end_summary(); one_process && !s.empty()) fmt::print(stderr, "{}\n", s);
}

int drive(VolumeRun& run, const VolumeRunOptions& opt) {
  SignalGuard guard;
  const Simulation& sim = run.sim();
  const std::size_t n0 = static_cast<std::size_t>(run.def().volume.count);
  Comm& comm = run.comm();
  const bool quiet = opt.quiet || !comm.root();
  Progress progress(quiet, run.def().t_end(), run.total_steps());
  const auto start = std::chrono::steady_clock::now();
  const std::int64_t first_step = sim.counters().steps;
  const std::uint64_t first_pairs = sim.counters().pair_evaluations;
  const std::uint64_t first_bytes = comm.bytes_sent;
  const std::clock_t first_cpu = std::clock();  // this process's CPU time (all its threads)
  run.write_info("running");
  while (!run.complete()) {
    run.step();
    const std::int64_t step = sim.counters().steps;
    progress.update(step, sim.time(), sim.particles().size(), n0);
    // Averaged steps cover several ticks: the interruption is due when a step reaches or passes it.
    if (opt.interrupt_at_step >= 0 && step >= opt.interrupt_at_step && step - sim.last_step_ticks() < opt.interrupt_at_step &&
        comm.rank() == comm.size() - 1)
      g_signal = SIGINT;
    // A signal that reached any rank stops them all at the same step; rank 0's clock decides the
    // periodic checkpoints of several ranks (one collective call for both).
    int flags[2] = {static_cast<int>(g_signal), comm.size() > 1 && comm.root() && run.checkpoint_due() ? 1 : 0};
    if (comm.size() > 1) comm.max(flags, 2);
    const int sig = flags[0];
    if (sig != 0) {
      progress.finish();
      run.checkpoint();
      run.write_info("interrupted");
      if (comm.root())
        fmt::print(stderr, "sonodem: {} at t = {:.6g} s (step {}): checkpoint written; continue with `sonodem resume {}`\n",
                   sig == SIGINT ? "interrupted" : "terminated", sim.time(), step, run.dir().string());
      return 128 + sig;
    }
    if (flags[1] != 0) {
      run.checkpoint();
      run.checkpoint_done();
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
  // The peak resident set of the process so far, checkpoints included (ru_maxrss is in KiB on
  // Linux), the largest over the ranks.
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const int peak_kib = comm.max(static_cast<int>(std::min<long>(usage.ru_maxrss, INT_MAX)));
  const std::int64_t steps_run = sim.counters().steps - first_step;
  if (!quiet) {
    print_timing(sim, wall, steps_run, sim.counters().pair_evaluations - first_pairs, sim.particles().size(),
                 comm.size() == 1);
    fmt::print(stderr, "loop CPU time: {:.2f} s on the busiest rank, {:.2f} s over all {} rank(s)\n", cpu_max_ms * 1e-3,
               static_cast<double>(cpu_sum_ms) * 1e-3, comm.size());
    fmt::print(stderr, "peak resident memory: {:.0f} MiB{}, {:.2f} KiB per particle of the {} at the start\n",
               peak_kib / 1024.0, comm.size() > 1 ? " on the largest rank" : "",
               peak_kib / static_cast<double>(std::max<std::size_t>(1, n0)), n0);
    if (comm.size() > 1)
      fmt::print(stderr, "MPI: {} ranks ({}); {:.4g} bytes sent per step by all ranks together\n", comm.size(),
                 run.share()->domain().describe(),
                 static_cast<double>(loop_bytes) / static_cast<double>(std::max<std::int64_t>(1, steps_run)));
  }
  if (comm.root())
    fmt::print("t = {:g} s: N/N0 = {:.4f} ({} of {} particles, {} merges); outputs in {}\n", sim.time(),
               static_cast<double>(sim.particles().size()) / static_cast<double>(n0), sim.particles().size(), n0,
               sim.counters().merges, run.dir().string());
  return 0;
}

}  // namespace

int run_volume(const CaseDef& def, const VolumeRunOptions& opt) {
  const auto run = VolumeRun::start_ranks(def, opt);
  if (run->share() && run->comm().root() && !opt.quiet)
    fmt::print(stderr, "{} ranks: {}\n", run->comm().size(), run->share()->domain().describe());
  return drive(*run, opt);
}

int resume_volume(const CaseDef& def, const VolumeRunOptions& opt) {
  const auto run = VolumeRun::resume_ranks(def, opt);
  if (run->complete()) {
    if (run->comm().root())
      fmt::print("the run in {} is already complete (t = {:g} s; `sonodem resume {} --t-end T` continues it to T)\n",
                 opt.dir.string(), run->sim().time(), opt.dir.string());
    return 0;
  }
  if (!opt.quiet && run->comm().root())
    fmt::print(stderr, "resuming {} at t = {:.6g} s (step {})\n", opt.dir.string(), run->sim().time(),
               run->sim().counters().steps);
  return drive(*run, opt);
}

}  // namespace sonodem
