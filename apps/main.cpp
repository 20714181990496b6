// sonodem: discrete element simulation of acoustic agglomeration (command line).
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <csignal>
#include <cstdio>

#include "apps/commands.hpp"
#include "io/case_def.hpp"
#include "parallel/comm.hpp"
#ifdef SONODEM_MPI
#include "parallel/mpi_comm.hpp"
#endif

namespace {
#ifdef SONODEM_MPI
// MPI for the lifetime of main; ranks run OpenMP threads, only the main thread calls MPI.
struct MpiSession {
  MpiSession(int& argc, char**& argv) {
    int provided = 0;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  }
  ~MpiSession() { MPI_Finalize(); }
};
#endif

// "2x1x1" -> {2, 1, 1}
std::array<int, 3> parse_bricks(const std::string& text) {
  std::array<int, 3> d{};
  char x1 = 0, x2 = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c%d", &d[0], &x1, &d[1], &x2, &d[2]) != 5 || x1 != 'x' || x2 != 'x' ||
      d[0] < 1 || d[1] < 1 || d[2] < 1)
    throw sonodem::ConfigError("--bricks = '" + text + "': expected PXxPYxPZ with whole numbers >= 1, e.g. 2x1x1");
  return d;
}
}  // namespace

int main(int argc, char** argv) {
  // A file over `ulimit -f` is then a write error that is reported, not a silent death.
  std::signal(SIGXFSZ, SIG_IGN);
  using namespace sonodem::app;
  namespace fs = std::filesystem;
#ifdef SONODEM_MPI
  MpiSession mpi(argc, argv);
  sonodem::MpiComm world(MPI_COMM_WORLD);
#else
  sonodem::SerialComm world;
#endif
  CLI::App app{"sonodem: discrete element simulation of acoustic agglomeration (docs/model.md)"};
  app.set_version_flag("--version", std::string("sonodem ") + SONODEM_VERSION);
  app.require_subcommand(1);

  CommonOptions common;
  common.comm = &world;
  std::string bricks;
  auto add_sets = [&](CLI::App* sub) {
    sub->add_option("--set", common.sets, "Override a case key: --set key=value (repeatable)")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  };

  fs::path case_file, out_dir;
  auto add_run_flags = [&](CLI::App* sub) {
    sub->add_flag("-q,--quiet", common.quiet, "No progress line or timing table");
    sub->add_option("--interrupt-at-step", common.interrupt_at_step, "Testing: act as if SIGINT came after this step")
        ->group("");  // hidden
    sub->add_option("--bricks", bricks, "MPI: brick grid PXxPYxPZ of the ranks (default: chosen from the rank count)");
  };
  auto* run = app.add_subcommand("run", "Run one case (pair: agglomeration time and trajectory; volume: a run directory)");
  run->add_option("case", case_file, "Case file (TOML)")->required();
  run->add_option("-o,--output", out_dir, "Output directory (default out/<case file stem>)");
  add_sets(run);
  add_run_flags(run);

  fs::path resume_dir, plot_dir;
  auto* resume = app.add_subcommand("resume", "Continue an interrupted volume run from its checkpoint");
  resume->add_option("dir", resume_dir, "Run directory")->required();
  resume->add_option("--t-end", common.t_end,
                     "Continue to this simulated time [s] instead of the case's run.t_end (extends a finished run)");
  add_run_flags(resume);
  auto* plot = app.add_subcommand("plot", "Plot N/N0(t) and the size distribution of a volume run (PNG)");
  plot->add_option("dir", plot_dir, "Run directory")->required();

  fs::path config, table, output;
  auto* pairs = app.add_subcommand("pairs", "Run a batch of pair cases from a CSV table, in parallel");
  pairs->add_option("--config", config, "Base pair case (TOML)")->required();
  pairs->add_option("--table", table, "Rows: f_hz, r_um, theta_deg required; qp optional; others copied")->required();
  pairs->add_option("--output", output, "Result CSV (input columns + t_agg_ms, agglomerated)")->required();
  add_sets(pairs);

  fs::path val_dir = "out/validate", val_case, val_table;
  bool no_plots = false;
  auto* validate = app.add_subcommand("validate", "Table 1 validation of two-particle agglomeration times (main job)");
  validate->add_option("-o,--output", val_dir, "Output directory")->capture_default_str();
  validate->add_option("--case", val_case, "Base case (default examples/gonzalez2003/pairs.toml)");
  validate->add_option("--table", val_table, "Rows (default examples/gonzalez2003/table1.csv)");
  validate->add_flag("--no-plots", no_plots, "Skip the PNG plots");

  fs::path st_out;
  auto* stable = app.add_subcommand("streaming-table", "Build the table of the streaming wake (docs/streaming.md)");
  stable->add_option("-o,--output", st_out, "Table file (default data/streaming_table.csv in the source tree)");

  fs::path sm_config, sm_points, sm_output, sm_plot;
  auto* smean = app.add_subcommand("streaming", "Mean streaming field around particle 1 of a pair case at given points");
  smean->add_option("--config", sm_config, "Pair case (TOML)")->required();
  smean->add_option("--points", sm_points, "CSV with columns r_um, theta_deg (others copied)")->required();
  smean->add_option("--output", sm_output, "CSV: the input plus u_r_mm_s, u_theta_mm_s and the quasi-steady average")->required();
  smean->add_option("--plot", sm_plot, "PNG: streamlines of the streaming field next to the quasi-steady average");
  add_sets(smean);

  EnsembleOptions ens;
  auto* ensemble = app.add_subcommand("ensemble", "Independent volume runs over seeds (and a key's values) across rank groups");
  ensemble->add_option("case", ens.case_file, "Volume case file (TOML)")->required();
  ensemble->add_option("--seeds", ens.seeds, "Seeds: 1-16, 1,3,5 or a mix")->capture_default_str();
  ensemble->add_option("--sweep", ens.sweep, "Also over one key's values: key=v1,v2,...");
  ensemble->add_option("-o,--output", ens.dir, "Ensemble directory (member runs, summary.csv, ensemble.png)")->required();
  ensemble->add_option("--groups", ens.groups, "MPI: rank groups that run members side by side (default: one per rank)");
  ensemble->add_flag("!--no-plot", ens.plot, "Skip the plot");
  add_sets(ensemble);
  add_run_flags(ensemble);

  auto* keys = app.add_subcommand("keys", "List every case key with its type, unit, default and accepted values");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // A command-line error is an input error like any other: one line, exit status 2.
    fmt::print(stderr, "sonodem: error: {} (see `sonodem --help`)\n", e.what());
    return 2;
  }
  try {
    if (!bricks.empty()) common.bricks = parse_bricks(bricks);
    if (*ensemble) return cmd_ensemble(ens, common);
    if (*resume) return cmd_resume(resume_dir, common);
    // Commands without a parallel form run on the first rank only.
    if (!world.root() && !*run) return 0;
    if (*run) {
      if (out_dir.empty()) out_dir = fs::path("out") / case_file.stem();
      return cmd_run(case_file, out_dir, common);
    }
    if (*pairs) return cmd_pairs(config, table, output, common);
    if (*validate) {
      if (val_case.empty()) val_case = source_dir() / "examples/gonzalez2003/pairs.toml";
      if (val_table.empty()) val_table = source_dir() / "examples/gonzalez2003/table1.csv";
      return cmd_validate(val_dir, val_case, val_table, !no_plots);
    }
    if (*keys) return cmd_keys();
    if (*smean) return cmd_streaming(sm_config, sm_points, sm_output, sm_plot, common);
    if (*stable) return cmd_streaming_table(st_out.empty() ? source_dir() / "data/streaming_table.csv" : st_out);
    if (*plot) return cmd_plot(plot_dir);
  } catch (const sonodem::ConfigError& e) {
    if (world.root()) fmt::print(stderr, "sonodem: error: {}\n", e.what());  // every rank sees the same
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "sonodem: error: {}\n", e.what());
#ifdef SONODEM_MPI
    // The other ranks may wait in a collective call: end them all.
    if (world.size() > 1) MPI_Abort(MPI_COMM_WORLD, 1);
#endif
    return 1;
  }
  return 0;
}
