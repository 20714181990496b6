#pragma once
// A batch of pair cases from a table (`sonodem pairs`): columns f_hz, r_um, theta_deg (required)
// and qp (optional) override the base case; every other column is copied through.
#include <vector>

#include "cases/pair.hpp"
#include "io/csv.hpp"

namespace sonodem {

// One validated case per row; errors name the row, the column and the key.
std::vector<CaseDef> pair_cases_from_table(const CaseDef& base, const CsvTable& table, const std::string& source);

// Runs the cases in parallel (OpenMP); results are in input order.
std::vector<PairResult> run_pair_cases(const std::vector<CaseDef>& cases);

// The input table with t_agg_ms (empty when not agglomerated) and agglomerated (true/false).
CsvTable pair_results_table(const CsvTable& input, const std::vector<PairResult>& results);

}  // namespace sonodem
