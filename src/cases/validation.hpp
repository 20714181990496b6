#pragma once
// The paper's two-particle experiment (Table 1, docs/model.md 9) as a list of experiments, each a
// set of overrides of one base case, compared row by row with the measured times and with the
// paper's DEM columns through the statistics of the paper's Eq. 25.
#include <string>
#include <vector>

#include "cases/pair_sweep.hpp"
#include "cases/stats.hpp"

namespace sonodem {

struct Experiment {
  std::string key;                // CSV column t_sonodem_<key>_ms
  std::string label;              // e.g. "Orth+AWK+MPRE"
  std::vector<std::string> sets;  // key=value overrides of the base case
  std::string paper_column;       // the paper's DEM column for the same physics
  std::string spec_column;        // the specification's own times ("" = none)
};

// Orth+AWK in both tangential conventions, Orth+AWK+MPRE (viscous radiation pressure), and the
// streaming wake in place of the quasi-steady one.
const std::vector<Experiment>& table1_experiments();

struct ExperimentRun {
  Experiment experiment;
  std::vector<PairResult> results;  // one per table row
};

// Relative deviations and the rows that did not agglomerate (1-based), left out of the stats.
struct Comparison {
  DeviationStats stats;
  std::vector<std::size_t> missing_rows;
  double worst = 0.0;           // the deviation of largest magnitude [-]
  std::size_t worst_row = 0;    // its row (1-based; 0 = none)
};

// Eq. 25 against experiment, (ref - t)/ref; against a model column, (t - ref)/ref. A zero or
// missing t means "not agglomerated" when results are given.
Comparison compare_times(const std::vector<double>& ref_ms, const std::vector<double>& t_ms, bool against_experiment,
                         const std::vector<PairResult>* results = nullptr);

// A numeric column of the table [its unit]; ConfigError names the column and row when it is not one.
std::vector<double> numeric_column(const CsvTable& table, const std::string& name, const std::string& source);
std::vector<double> times_ms(const std::vector<PairResult>& results);  // 0 where not agglomerated

struct Table1Validation {
  CsvTable table;
  std::vector<ExperimentRun> runs;
  // The input table with one column t_sonodem_<key>_ms per experiment (empty: not agglomerated).
  CsvTable output_table() const;
};

// Runs every experiment over the rows of the table (each row as `sonodem pairs` does).
Table1Validation run_table1_validation(const CaseDef& base, const CsvTable& table, const std::string& source,
                                       const std::vector<Experiment>& experiments = table1_experiments());

}  // namespace sonodem
