#include "apps/commands.hpp"

#include <fmt/format.h>

#include <spawn.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>

#include "cases/pair_sweep.hpp"
#include "cases/volume_run.hpp"
#include "io/config.hpp"
#include "io/run_info.hpp"
#include "parallel/comm.hpp"
#include "physics/acoustic_field.hpp"

extern char** environ;

namespace sonodem::app {

namespace fs = std::filesystem;

fs::path source_dir() {
  if (const char* env = std::getenv("SONODEM_SOURCE_DIR")) return env;
  return SONODEM_SOURCE_DIR;
}

// No shell: the script and its arguments go to python3 as an argument vector, so that quotes,
// spaces, dollar signs and any other bytes in a path are only ever a path.
int run_python(const fs::path& script, const std::vector<std::string>& args) {
  std::vector<std::string> argv_s{"/usr/bin/python3", script.string()};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int err = ::posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ);
  if (err != 0) {
    fmt::print(stderr, "sonodem: cannot start {}: {}\n", argv_s[0], std::strerror(err));
    return 1;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) {
      fmt::print(stderr, "sonodem: waiting for {}: {}\n", script.string(), std::strerror(errno));
      return 1;
    }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return 0;
  if (WIFSIGNALED(status))
    fmt::print(stderr, "sonodem: {} was killed by signal {}\n", script.string(), WTERMSIG(status));
  else
    fmt::print(stderr, "sonodem: {} exited with status {}\n", script.string(), WEXITSTATUS(status));
  return 1;
}

namespace {
int run_pair_case(const CaseDef& def, const fs::path& out_dir) {
  fs::create_directories(out_dir);
  const fs::path traj = out_dir / "trajectory.csv";
  std::ofstream out(traj);
  if (!out) throw ConfigError(fmt::format("cannot write '{}'", traj.string()));
  out << "t_s,x1_m,y1_m,z1_m,x2_m,y2_m,z2_m,separation_m,angle_deg\n";
  const PairResult r = run_pair(def, [&](const TrajectorySample& s) {
    out << fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.6g}\n", s.t, s.x1.x, s.x1.y, s.x1.z,
                       s.x2.x, s.x2.y, s.x2.z, s.separation, s.angle_deg);
  });
  const Gas gas{def.gas.viscosity, def.gas.density, def.gas.sound_speed};
  RunInfo info{{{"u0_m_s", def.acoustic.u0 ? *def.acoustic.u0 : velocity_amplitude_from_spl(*def.acoustic.spl, gas)},
                {"dt_s", time_step(def)},
                {"steps", static_cast<double>(r.steps)},
                {"t_agg_s", r.agglomerated ? r.t_agg_s : std::numeric_limits<double>::quiet_NaN()}},  // null in JSON
               r.agglomerated ? "complete: agglomerated" : "complete: not agglomerated"};
  write_run_json(out_dir / "run.json", def, info);
  if (r.agglomerated)
    fmt::print("agglomeration time: {:.3f} ms ({} steps)\n", r.t_agg_s * 1e3, r.steps);
  else
    fmt::print("not agglomerated by run.t_end = {} s (final separation {:.2f} um)\n", def.t_end(),
               r.final_separation_m * 1e6);
  fmt::print("trajectory: {}\n", traj.string());
  return 0;
}
}  // namespace

void warn_unused_keys(const CaseDef& def, const CommonOptions& opt) {
  if (opt.comm && !opt.comm->root()) return;
  for (const std::string& w : unused_keys(def)) fmt::print(stderr, "sonodem: warning: {}\n", w);
}

int cmd_run(const fs::path& case_file, const fs::path& out_dir, const CommonOptions& opt) {
  const CaseDef def = load_case(case_file, opt.sets);
  warn_unused_keys(def, opt);
  if (def.is_pair()) return opt.comm && !opt.comm->root() ? 0 : run_pair_case(def, out_dir);  // one rank
  return run_volume(def, {out_dir, opt.quiet, opt.interrupt_at_step, opt.comm, opt.bricks});
}

int cmd_resume(const fs::path& dir, const CommonOptions& opt) {
  if (!fs::exists(dir / "checkpoint.bin"))
    throw ConfigError(fmt::format("'{}' holds no checkpoint.bin: not a volume run directory", dir.string()));
  const CaseDef def = load_case(dir / "case.toml");
  return resume_volume(def, {dir, opt.quiet, opt.interrupt_at_step, opt.comm, opt.bricks, opt.t_end});
}

int cmd_plot(const fs::path& dir) {
  if (!fs::exists(dir / "timeseries.csv"))
    throw ConfigError(fmt::format("'{}' holds no timeseries.csv: not a volume run directory", dir.string()));
  if (run_python(source_dir() / "scripts/plot_volume.py", {dir.string()}) != 0) {
    fmt::print(stderr, "sonodem: error: plotting failed (needs /usr/bin/python3 with matplotlib)\n");
    return 1;
  }
  fmt::print("plots: {}, {}\n", (dir / "n_over_n0.png").string(), (dir / "size_distribution.png").string());
  return 0;
}

int cmd_pairs(const fs::path& config, const fs::path& table, const fs::path& output, const CommonOptions& opt) {
  const CaseDef base = load_case(config, opt.sets);
  warn_unused_keys(base, opt);
  const CsvTable rows = read_csv(table);
  const auto cases = pair_cases_from_table(base, rows, table.string());
  const auto results = run_pair_cases(cases);
  write_csv(output, pair_results_table(rows, results));
  return 0;
}

int cmd_keys() {
  fmt::print("{}", describe_keys_markdown());
  return 0;
}

}  // namespace sonodem::app
