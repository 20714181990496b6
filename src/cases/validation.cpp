#include "cases/validation.hpp"

#include <fmt/format.h>

#include "cases/pair_sweep.hpp"

namespace sonodem {

ValidationRun run_validation(const CaseDef& base, const CsvTable& table, const std::string& source) {
  ValidationRun run;
  run.table = table;
  for (const char* convention : {"paper", "oseen"}) {
    CaseDef def = base;
    def.wake.tangential = convention;
    validate(def);
    run.conventions.emplace_back(convention);
    run.results.push_back(run_pair_cases(pair_cases_from_table(def, run.table, source)));
  }
  return run;
}

CsvTable validation_table(const ValidationRun& run) {
  CsvTable out = run.table;
  for (std::size_t s = 0; s < run.conventions.size(); ++s) {
    out.header.push_back(fmt::format("t_sonodem_{}_ms", run.conventions[s]));
    for (std::size_t k = 0; k < out.rows.size(); ++k) {
      const PairResult& r = run.results[s][k];
      out.rows[k].push_back(r.agglomerated ? fmt::format("{:.4f}", r.t_agg_s * 1e3) : "");
    }
  }
  return out;
}

}  // namespace sonodem
