// `sonodem validate`: the paper's two-particle experiment (Table 1) as the experiments of
// src/cases/validation.cpp, with the statistics of the paper's Eq. 25 and the paper's finding on
// mutual radiation pressure in one line.
#include <fmt/format.h>

#include <algorithm>

#include "apps/commands.hpp"
#include "cases/validation.hpp"
#include "io/config.hpp"

namespace sonodem::app {

namespace fs = std::filesystem;

namespace {

void print_stats_line(const std::string& label, const Comparison& c) {
  const auto& s = c.stats;
  fmt::print("  {:<34} {:>3}  {:>+8.1f}%  {:>7.1f}%  {:>8.1f}%  {:>+8.2f}% (row {})", label, s.count, 100 * s.mean,
             100 * s.sd, 100 * s.mean_abs, 100 * c.worst, c.worst_row);
  if (!c.missing_rows.empty())
    fmt::print("   ({} not agglomerated: rows {})", c.missing_rows.size(), fmt::join(c.missing_rows, ", "));
  fmt::print("\n");
}

void print_stats_header(const char* title) {
  fmt::print("{}\n  {:<34} {:>3}  {:>9}  {:>8}  {:>9}  {:>9}\n", title, "source", "n", "mean", "SD", "mean|e|", "worst");
}

void print_rows(const Table1Validation& v, const std::vector<double>& t_exp, const std::vector<double>& dem,
                const std::vector<double>& dem_mpre) {
  const CsvTable& t = v.table;
  fmt::print("{:>4} {:>6} {:>6} {:>6} {:>8} | {:>9} {:>9} |", "row", "f_Hz", "r_um", "theta", "t_exp", "paper",
             "paper+M");
  for (const auto& run : v.runs) fmt::print(" {:>9}", run.experiment.key);
  fmt::print("\n");
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    fmt::print("{:>4} {:>6} {:>6} {:>6} {:>8.2f} | {:>9.2f} {:>9.2f} |", k + 1, t.rows[k][t.column("f_hz")],
               t.rows[k][t.column("r_um")], t.rows[k][t.column("theta_deg")], t_exp[k], dem[k], dem_mpre[k]);
    for (const auto& run : v.runs) {
      const PairResult& r = run.results[k];
      fmt::print(" {:>9}", r.agglomerated ? fmt::format("{:.2f}", r.t_agg_s * 1e3) : "--");
    }
    fmt::print("\n");
  }
  fmt::print("(times in ms; paper / paper+M = the paper's Orth+AWK / Orth+AWK+MPRE; -- = not agglomerated by "
             "run.t_end)\n");
}

const ExperimentRun* find_run(const Table1Validation& v, const std::string& key) {
  for (const auto& r : v.runs)
    if (r.experiment.key == key) return &r;
  return nullptr;
}

// The paper's headline: adding the radiation pressure lengthens the times and worsens Eq. 25.
void print_finding(const Table1Validation& v, const std::vector<double>& t_exp, const std::vector<double>& dem,
                   const std::vector<double>& dem_mpre) {
  const ExperimentRun *without = find_run(v, "paper"), *with = find_run(v, "mpre");
  if (!without || !with) return;
  auto ratio_range = [](const std::vector<double>& a, const std::vector<double>& b) {
    std::vector<double> r;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (a[k] > 0.0 && b[k] > 0.0) r.push_back(b[k] / a[k]);
    if (r.empty()) return std::string("n/a");
    return fmt::format("{:.1f}-{:.1f}x", *std::min_element(r.begin(), r.end()), *std::max_element(r.begin(), r.end()));
  };
  const auto ours = times_ms(without->results), ours_m = times_ms(with->results);
  const auto e_dem = compare_times(t_exp, dem, true), e_dem_m = compare_times(t_exp, dem_mpre, true);
  const auto e_ours = compare_times(t_exp, ours, true, &without->results);
  const auto e_ours_m = compare_times(t_exp, ours_m, true, &with->results);
  fmt::print("\nThe paper's finding: mutual radiation pressure (MPRE) worsens the agreement with experiment.\n");
  fmt::print("  {:<10} times with MPRE / without: {:>9}   Eq. 25 mean: {:+.1f}% -> {:+.1f}%   SD: {:.1f}% -> {:.1f}%\n",
             "paper DEM", ratio_range(dem, dem_mpre), 100 * e_dem.stats.mean, 100 * e_dem_m.stats.mean,
             100 * e_dem.stats.sd, 100 * e_dem_m.stats.sd);
  fmt::print("  {:<10} times with MPRE / without: {:>9}   Eq. 25 mean: {:+.1f}% -> {:+.1f}%   SD: {:.1f}% -> {:.1f}%\n",
             "sonodem", ratio_range(ours, ours_m), 100 * e_ours.stats.mean, 100 * e_ours_m.stats.mean,
             100 * e_ours.stats.sd, 100 * e_ours_m.stats.sd);
}

void print_statistics(const Table1Validation& v, const std::vector<double>& t_exp, const std::vector<double>& dem,
                      const std::vector<double>& dem_mpre) {
  print_stats_header("\nAgainst experiment, (t_exp - t)/t_exp (the paper's Eq. 25):");
  print_stats_line("paper DEM, Orth+AWK", compare_times(t_exp, dem, true));
  print_stats_line("paper DEM, Orth+AWK+MPRE", compare_times(t_exp, dem_mpre, true));
  for (const auto& run : v.runs)
    print_stats_line("sonodem, " + run.experiment.label, compare_times(t_exp, times_ms(run.results), true, &run.results));

  print_stats_header("\nAgainst the paper's DEM for the same physics, (t - t_paper)/t_paper:");
  for (const auto& run : v.runs) {
    const auto ref = numeric_column(v.table, run.experiment.paper_column, "validation table");
    print_stats_line(fmt::format("{} vs {}", run.experiment.key, run.experiment.paper_column),
                     compare_times(ref, times_ms(run.results), false, &run.results));
  }
  print_stats_header("\nAgainst the specification's own times (docs/model.md 9), (t - t_spec)/t_spec:");
  for (const auto& run : v.runs) {
    if (run.experiment.spec_column.empty() || v.table.column(run.experiment.spec_column) < 0) continue;
    const auto ref = numeric_column(v.table, run.experiment.spec_column, "validation table");
    print_stats_line(fmt::format("{} vs {}", run.experiment.key, run.experiment.spec_column),
                     compare_times(ref, times_ms(run.results), false, &run.results));
  }
}

}  // namespace

int cmd_validate(const fs::path& out_dir, const fs::path& case_file, const fs::path& table_file, bool plots) {
  const CsvTable table = read_csv(table_file);
  const auto t_exp = numeric_column(table, "t_exp_ms", table_file.string());
  const auto dem = numeric_column(table, "t_dem_ms", table_file.string());
  const auto dem_mpre = numeric_column(table, "t_dem_mpre_ms", table_file.string());
  const Table1Validation v = run_table1_validation(load_case(case_file), table, table_file.string());

  fmt::print("Two-particle agglomeration times, Table 1 of the paper ({} rows; base case {})\n", table.rows.size(),
             case_file.string());
  print_rows(v, t_exp, dem, dem_mpre);
  print_statistics(v, t_exp, dem, dem_mpre);
  print_finding(v, t_exp, dem, dem_mpre);

  const fs::path csv = out_dir / "validation.csv";
  write_csv(csv, v.output_table());
  fmt::print("\ntable: {}\n", csv.string());
  if (!plots) return 0;
  if (run_python(source_dir() / "scripts/plot_validation.py", {csv.string(), out_dir.string()}) != 0) {
    fmt::print(stderr, "sonodem: error: plotting failed (needs /usr/bin/python3 with matplotlib)\n");
    return 1;
  }
  fmt::print("plots: {}, {}, {}\n", (out_dir / "agglomeration_time.png").string(), (out_dir / "deviation.png").string(),
             (out_dir / "deviation_mpre.png").string());
  return 0;
}

}  // namespace sonodem::app
