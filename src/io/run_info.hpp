#pragma once
// run.json: the resolved configuration, the version and the conventions of a run, so that every
// result can be traced to its inputs.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "io/case_def.hpp"

namespace sonodem {

struct RunInfo {
  std::vector<std::pair<std::string, double>> derived;  // name (with unit) and value
  std::string status;                                   // "running", "interrupted", "complete"
};

void write_run_json(const std::filesystem::path& file, const CaseDef& def, const RunInfo& info);

}  // namespace sonodem
