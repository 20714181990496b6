#pragma once
// Ensembles of independent volume runs (seeds, optionally times the values of one swept key):
// the member list, and the summary of their N/N0(t) (mean and spread over the seeds of each value).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sonodem {

struct EnsembleMember {
  std::string value;           // the swept key's value ("" without a sweep)
  std::uint64_t seed = 0;      // run.seed
  std::filesystem::path dir;   // run directory, relative to the ensemble directory
};

// "1-16", "3", "1,4,9" or a mix ("1-4,10"); throws ConfigError naming --seeds otherwise.
std::vector<std::uint64_t> parse_seeds(const std::string& text);
// "key=v1,v2,..." -> key and values; throws ConfigError naming --sweep otherwise.
std::pair<std::string, std::vector<std::string>> parse_sweep(const std::string& text);

// Every (value, seed), values outer; directories seed_0001 or <key>_<value>/seed_0001.
std::vector<EnsembleMember> ensemble_members(const std::vector<std::uint64_t>& seeds, const std::string& key,
                                             const std::vector<std::string>& values);

// Reads each member's timeseries.csv and writes summary.csv in dir: per value and output time,
// the number of members, the mean, standard deviation (n - 1), minimum and maximum of N/N0.
// Rows are matched by their time column. Returns the number of rows written.
std::size_t write_ensemble_summary(const std::filesystem::path& dir, const std::vector<EnsembleMember>& members);

}  // namespace sonodem
