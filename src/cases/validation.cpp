#include "cases/validation.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>

namespace sonodem {

const std::vector<Experiment>& table1_experiments() {
  static const std::vector<Experiment> list = {
      {"paper", "Orth+AWK, paper conv.", {"wake.tangential=paper"}, "t_dem_ms", "t_spec_ms"},
      {"oseen", "Orth+AWK, oseen conv.", {"wake.tangential=oseen"}, "t_dem_ms", ""},
      {"mpre", "Orth+AWK+MPRE (viscous)",
       {"wake.tangential=paper", "radiation_pressure.enabled=true", "radiation_pressure.model=viscous"},
       "t_dem_mpre_ms", "t_spec_mpre_ms"},
      // docs/model.md 5.2: the wake of the unsteady Navier-Stokes equations (no paper counterpart;
      // compared with the paper's Orth+AWK column).
      {"streaming", "Orth+streaming wake", {"wake.model=streaming"}, "t_dem_ms", ""},
  };
  return list;
}

Comparison compare_times(const std::vector<double>& ref, const std::vector<double>& t, bool against_experiment,
                         const std::vector<PairResult>* results) {
  Comparison c;
  std::vector<double> d;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    if (results && !(*results)[k].agglomerated) {
      c.missing_rows.push_back(k + 1);
      continue;
    }
    d.push_back(against_experiment ? (ref[k] - t[k]) / ref[k] : (t[k] - ref[k]) / ref[k]);
    if (c.worst_row == 0 || std::abs(d.back()) > std::abs(c.worst)) {
      c.worst = d.back();
      c.worst_row = k + 1;
    }
  }
  c.stats = deviation_stats(d);
  return c;
}

std::vector<double> numeric_column(const CsvTable& t, const std::string& name, const std::string& source) {
  const int c = t.column(name);
  if (c < 0) throw ConfigError(fmt::format("{}: missing column '{}'", source, name));
  std::vector<double> out;
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const std::string& s = t.rows[k][static_cast<std::size_t>(c)];
    double v = 0.0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || !(v > 0.0))
      throw ConfigError(fmt::format("{}: row {}, column {} = '{}': expected a positive number", source, k + 1, name, s));
    out.push_back(v);
  }
  return out;
}

std::vector<double> times_ms(const std::vector<PairResult>& r) {
  std::vector<double> t;
  for (const auto& x : r) t.push_back(x.agglomerated ? x.t_agg_s * 1e3 : 0.0);
  return t;
}

CsvTable Table1Validation::output_table() const {
  CsvTable out = table;
  for (const auto& run : runs) {
    out.header.push_back(fmt::format("t_sonodem_{}_ms", run.experiment.key));
    for (std::size_t k = 0; k < out.rows.size(); ++k)
      out.rows[k].push_back(run.results[k].agglomerated ? fmt::format("{:.4f}", run.results[k].t_agg_s * 1e3) : "");
  }
  return out;
}

Table1Validation run_table1_validation(const CaseDef& base, const CsvTable& table, const std::string& source,
                                       const std::vector<Experiment>& experiments) {
  Table1Validation v{table, {}};
  for (const auto& e : experiments) {
    CaseDef def = base;
    for (const auto& s : e.sets) apply_override(def, s);
    validate(def);
    v.runs.push_back({e, run_pair_cases(pair_cases_from_table(def, table, source))});
  }
  return v;
}

}  // namespace sonodem
