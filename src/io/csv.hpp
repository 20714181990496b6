#pragma once
// Minimal CSV tables (header row, comma separated, no quoted commas): enough for pair tables
// and result files, which sonodem writes itself.
#include <filesystem>
#include <string>
#include <vector>

namespace sonodem {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  // Index of a column, or -1.
  int column(const std::string& name) const;
};

CsvTable read_csv(const std::filesystem::path& file);  // throws ConfigError
void write_csv(const std::filesystem::path& file, const CsvTable& table);

}  // namespace sonodem
