#pragma once
// The Table 1 experiment of `sonodem validate` (MODEL.md section 9): every row of the table as a
// pair case, in both tangential conventions. The command line prints and plots it; the Python
// module returns validation_table() as a DataFrame.
#include <string>
#include <vector>

#include "cases/pair.hpp"
#include "io/csv.hpp"

namespace sonodem {

struct ValidationRun {
  CsvTable table;                                // the input rows
  std::vector<std::string> conventions;          // wake.tangential of each series: "paper", "oseen"
  std::vector<std::vector<PairResult>> results;  // [series][row]
};

// Runs the rows on the base case once per convention, in parallel; source names the table in
// messages. Throws ConfigError.
ValidationRun run_validation(const CaseDef& base, const CsvTable& table, const std::string& source);

// The input table with t_sonodem_<convention>_ms per series ("" when not agglomerated, else %.4f).
CsvTable validation_table(const ValidationRun& run);

}  // namespace sonodem
