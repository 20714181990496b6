#include "cases/pair_sweep.hpp"

#include <fmt/format.h>

#include <charconv>

namespace sonodem {

namespace {
struct ColumnMap {
  const char* column;
  const char* key;
  double scale;  // column unit to the key's unit
  bool required;
};
constexpr ColumnMap kColumns[] = {
    {"f_hz", "acoustic.frequency", 1.0, true},
    {"r_um", "pair.separation", 1e-6, true},
    {"theta_deg", "pair.angle", 1.0, true},
    {"qp", "entrainment.qp", 1.0, false},
};
}  // namespace

std::vector<CaseDef> pair_cases_from_table(const CaseDef& base, const CsvTable& table, const std::string& source) {
  if (!base.is_pair()) throw ConfigError("sonodem pairs needs a pair case: case.type = \"pair\"");
  std::vector<int> index;
  for (const auto& c : kColumns) {
    index.push_back(table.column(c.column));
    if (c.required && index.back() < 0)
      throw ConfigError(fmt::format("{}: missing column '{}' (required: f_hz, r_um, theta_deg; optional: qp)", source,
                                    c.column));
  }
  std::vector<CaseDef> cases;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    CaseDef def = base;
    const std::string where = fmt::format("{}: data row {}", source, r + 1);
    std::string columns;  // the columns this row sets, for a cross-key error
    for (std::size_t c = 0; c < index.size(); ++c) {
      if (index[c] < 0) continue;
      const std::string& text = table.rows[r][static_cast<std::size_t>(index[c])];
      if (text.empty() && !kColumns[c].required) continue;
      const char* col = kColumns[c].column;
      double v = 0.0;
      const char *b = text.data(), *e = text.data() + text.size();
      if (!text.empty() && text.front() == '+') ++b;
      const auto res = std::from_chars(b, e, v);
      if (res.ec == std::errc::result_out_of_range && res.ptr == e)
        throw ConfigError(fmt::format("{}, column {} = '{}': beyond the range of a double", where, col, text));
      if (text.empty() || res.ec != std::errc() || res.ptr != e)
        throw ConfigError(fmt::format("{}, column {} = '{}' is not a number", where, col, text));
      try {
        set_value(def, *find_key(kColumns[c].key), v * kColumns[c].scale);
      } catch (const ConfigError& err) {
        throw ConfigError(fmt::format("{}, column {} = '{}': {}", where, col, text, err.what()));
      }
      columns += fmt::format("{}{} = {}", columns.empty() ? "" : ", ", col, text);
    }
    try {
      validate(def);
    } catch (const ConfigError& err) {
      throw ConfigError(fmt::format("{} ({}): {}", where, columns, err.what()));
    }
    cases.push_back(std::move(def));
  }
  return cases;
}

std::vector<PairResult> run_pair_cases(const std::vector<CaseDef>& cases) {
  std::vector<PairResult> results(cases.size());
  const auto n = static_cast<std::int64_t>(cases.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (std::int64_t r = 0; r < n; ++r) results[static_cast<std::size_t>(r)] = run_pair(cases[static_cast<std::size_t>(r)]);
  return results;
}

CsvTable pair_results_table(const CsvTable& input, const std::vector<PairResult>& results) {
  CsvTable out = input;
  auto column_of = [&](const std::string& name) {
    int c = out.column(name);
    if (c >= 0) return static_cast<std::size_t>(c);
    out.header.push_back(name);
    for (auto& row : out.rows) row.emplace_back();
    return out.header.size() - 1;
  };
  const std::size_t t_col = column_of("t_agg_ms"), a_col = column_of("agglomerated");
  for (std::size_t r = 0; r < results.size(); ++r) {
    out.rows[r][t_col] = results[r].agglomerated ? fmt::format("{:.4f}", results[r].t_agg_s * 1e3) : "";
    out.rows[r][a_col] = results[r].agglomerated ? "true" : "false";
  }
  return out;
}

}  // namespace sonodem
