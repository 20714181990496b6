// `sonodem validate`: the paper's two-particle experiment (Table 1) in both tangential
// conventions, with the statistics of the paper's Eq. 25.
#include <fmt/format.h>

#include <charconv>
#include <fstream>

#include "apps/commands.hpp"
#include "cases/stats.hpp"
#include "cases/validation.hpp"
#include "io/config.hpp"

namespace sonodem::app {

namespace fs = std::filesystem;

namespace {

std::vector<double> numeric_column(const CsvTable& t, const std::string& name) {
  const int c = t.column(name);
  if (c < 0) throw ConfigError(fmt::format("validation table: missing column '{}'", name));
  std::vector<double> out;
  for (const auto& row : t.rows) {
    const std::string& s = row[static_cast<std::size_t>(c)];
    double v = 0.0;
    if (std::from_chars(s.data(), s.data() + s.size(), v).ec != std::errc())
      throw ConfigError(fmt::format("validation table: column {} = '{}' is not a number", name, s));
    out.push_back(v);
  }
  return out;
}

// (ref - t)/ref when against experiment (Eq. 25); (t - ref)/ref against a model column.
DeviationStats stats_against(const std::vector<double>& ref, const std::vector<double>& t, bool experiment,
                             std::vector<std::size_t>* missing, const std::vector<PairResult>* res = nullptr) {
  std::vector<double> d;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    if (res && !(*res)[k].agglomerated) {
      if (missing) missing->push_back(k + 1);
      continue;
    }
    d.push_back(experiment ? (ref[k] - t[k]) / ref[k] : (t[k] - ref[k]) / ref[k]);
  }
  return deviation_stats(d);
}

std::vector<double> times_ms(const std::vector<PairResult>& r) {
  std::vector<double> t;
  for (const auto& x : r) t.push_back(x.agglomerated ? x.t_agg_s * 1e3 : 0.0);
  return t;
}

void print_stats_line(const std::string& label, const DeviationStats& s, const std::vector<std::size_t>& missing) {
  fmt::print("  {:<24} {:>3}  {:>+8.1f}%  {:>7.1f}%  {:>8.1f}%", label, s.count, 100 * s.mean, 100 * s.sd,
             100 * s.mean_abs);
  if (!missing.empty()) fmt::print("   ({} not agglomerated: rows {})", missing.size(), fmt::join(missing, ", "));
  fmt::print("\n");
}

}  // namespace

int cmd_validate(const fs::path& out_dir, const fs::path& case_file, const fs::path& table_file, bool plots) {
  const ValidationRun run = run_validation(load_case(case_file), read_csv(table_file), table_file.string());
  const CsvTable& table = run.table;
  const auto t_exp = numeric_column(table, "t_exp_ms");
  const auto t_paper = numeric_column(table, "t_dem_ms");
  const int spec_col = table.column("t_spec_ms");
  const auto& series = run.results;  // [0] paper convention, [1] oseen
  const auto t_ours = times_ms(series[0]), t_oseen = times_ms(series[1]);

  fmt::print("Two-particle agglomeration times, Table 1 of the paper ({} rows; base case {})\n", table.rows.size(),
             case_file.string());
  fmt::print("{:>4} {:>6} {:>6} {:>6} {:>8} {:>9} {:>12} {:>12}\n", "row", "f_Hz", "r_um", "theta", "t_exp", "t_paper",
             "ours(paper)", "ours(oseen)");
  auto shown = [](const PairResult& r) { return r.agglomerated ? fmt::format("{:.2f}", r.t_agg_s * 1e3) : "--"; };
  for (std::size_t k = 0; k < table.rows.size(); ++k) {
    const auto& row = table.rows[k];
    fmt::print("{:>4} {:>6} {:>6} {:>6} {:>8.2f} {:>9.2f} {:>12} {:>12}\n", k + 1, row[table.column("f_hz")],
               row[table.column("r_um")], row[table.column("theta_deg")], t_exp[k], t_paper[k],
               shown(series[0][k]), shown(series[1][k]));
  }
  fmt::print("(times in ms; -- = not agglomerated by run.t_end)\n\n");

  fmt::print("Against experiment, (t_exp - t)/t_exp (the paper's Eq. 25):\n");
  fmt::print("  {:<24} {:>3}  {:>9}  {:>8}  {:>9}\n", "source", "n", "mean", "SD", "mean|e|");
  std::vector<std::size_t> none, miss_p, miss_o, miss_p2, miss_o2;
  print_stats_line("paper DEM (t_dem_ms)", stats_against(t_exp, t_paper, true, nullptr), none);
  const auto sp = stats_against(t_exp, t_ours, true, &miss_p, &series[0]);
  print_stats_line("sonodem, paper conv.", sp, miss_p);
  const auto so = stats_against(t_exp, t_oseen, true, &miss_o, &series[1]);
  print_stats_line("sonodem, oseen conv.", so, miss_o);
  fmt::print("\nAgainst the paper's DEM, (t - t_paper)/t_paper:\n");
  print_stats_line("sonodem, paper conv.", stats_against(t_paper, t_ours, false, &miss_p2, &series[0]), miss_p2);
  print_stats_line("sonodem, oseen conv.", stats_against(t_paper, t_oseen, false, &miss_o2, &series[1]), miss_o2);
  if (spec_col >= 0) {
    std::vector<std::size_t> m;
    const auto ss = stats_against(numeric_column(table, "t_spec_ms"), t_ours, false, &m, &series[0]);
    fmt::print("\nAgainst MODEL.md's own times, (t - t_spec)/t_spec:\n");
    print_stats_line("sonodem, paper conv.", ss, m);
  }

  // The table as CSV, then the plots.
  const CsvTable out = validation_table(run);
  const fs::path csv = out_dir / "validation.csv";
  write_csv(csv, out);
  fmt::print("\ntable: {}\n", csv.string());
  if (!plots) return 0;
  if (run_python(source_dir() / "scripts/plot_validation.py", {csv.string(), out_dir.string()}) != 0) {
    fmt::print(stderr, "sonodem: error: plotting failed (needs /usr/bin/python3 with matplotlib)\n");
    return 1;
  }
  fmt::print("plots: {}, {}\n", (out_dir / "agglomeration_time.png").string(), (out_dir / "deviation.png").string());
  return 0;
}

}  // namespace sonodem::app
