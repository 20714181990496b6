#include "cases/ensemble.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

#include "io/case_def.hpp"
#include "io/csv.hpp"

namespace sonodem {

namespace fs = std::filesystem;

namespace {
std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t a = 0;
  for (std::size_t b; (b = s.find(sep, a)) != std::string::npos; a = b + 1) out.push_back(s.substr(a, b - a));
  out.push_back(s.substr(a));
  return out;
}
std::uint64_t to_seed(const std::string& s, const std::string& whole) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 18)
    throw ConfigError(fmt::format("--seeds = '{}': expected seeds like 1-16 or 1,3,5 (integers 0 to 1e18)", whole));
  return std::stoull(s);
}
// Directory-safe form of a value: letters, digits, '.', '-' kept, anything else '_'.
std::string safe(const std::string& v) {
  std::string out = v;
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-') c = '_';
  return out;
}
}  // namespace

std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  std::vector<std::uint64_t> seeds;
  for (const std::string& part : split(text, ',')) {
    const auto dash = part.find('-');
    if (dash == std::string::npos) {
      seeds.push_back(to_seed(part, text));
      continue;
    }
    const std::uint64_t a = to_seed(part.substr(0, dash), text), b = to_seed(part.substr(dash + 1), text);
    if (b < a || b - a >= 100000)
      throw ConfigError(fmt::format("--seeds = '{}': range {} must run upwards, at most 100000 seeds", text, part));
    for (std::uint64_t s = a; s <= b; ++s) seeds.push_back(s);
  }
  std::vector<std::uint64_t> sorted = seeds;
  std::sort(sorted.begin(), sorted.end());
  if (std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end())
    throw ConfigError(fmt::format("--seeds = '{}': a seed appears twice", text));
  return seeds;
}

std::pair<std::string, std::vector<std::string>> parse_sweep(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw ConfigError(fmt::format("--sweep = '{}': expected key=value1,value2,...", text));
  auto values = split(text.substr(eq + 1), ',');
  if (std::any_of(values.begin(), values.end(), [](const std::string& v) { return v.empty(); }))
    throw ConfigError(fmt::format("--sweep = '{}': an empty value", text));
  return {text.substr(0, eq), values};
}

std::vector<EnsembleMember> ensemble_members(const std::vector<std::uint64_t>& seeds, const std::string& key,
                                             const std::vector<std::string>& values) {
  std::vector<EnsembleMember> out;
  const std::vector<std::string> vals = values.empty() ? std::vector<std::string>{""} : values;
  for (const std::string& v : vals)
    for (std::uint64_t s : seeds) {
      const fs::path seed_dir = fmt::format("seed_{:04d}", s);
      out.push_back({v, s, v.empty() ? seed_dir : fs::path(safe(key) + "_" + safe(v)) / seed_dir});
    }
  return out;
}

std::size_t write_ensemble_summary(const fs::path& dir, const std::vector<EnsembleMember>& members) {
  // (value index, row index) -> time text and samples; the time text must agree across members.
  std::map<std::pair<std::size_t, std::size_t>, std::pair<std::string, std::vector<double>>> rows;
  std::vector<std::string> values;
  for (const EnsembleMember& m : members) {
    auto it = std::find(values.begin(), values.end(), m.value);
    const std::size_t v = static_cast<std::size_t>(it - values.begin());
    if (it == values.end()) values.push_back(m.value);
    const fs::path file = dir / m.dir / "timeseries.csv";
    if (!fs::exists(file)) continue;  // an interrupted member
    const CsvTable t = read_csv(file);
    const int ct = t.column("t"), cn = t.column("n_over_n0");
    if (ct < 0 || cn < 0) throw ConfigError(fmt::format("'{}' has no t and n_over_n0 columns", file.string()));
    for (std::size_t r = 0; r < t.rows.size(); ++r) {
      auto& slot = rows[{v, r}];
      if (slot.first.empty()) slot.first = t.rows[r][ct];
      if (slot.first != t.rows[r][ct])
        throw ConfigError(fmt::format("'{}' row {}: t = {} where other members have {}", file.string(), r + 1,
                                      t.rows[r][ct], slot.first));
      slot.second.push_back(std::stod(t.rows[r][cn]));
    }
  }
  CsvTable out;
  out.header = {"value", "t", "members", "mean_n_over_n0", "std_n_over_n0", "min_n_over_n0", "max_n_over_n0"};
  for (const auto& [key, row] : rows) {
    const auto& x = row.second;
    double mean = 0.0;
    for (double s : x) mean += s;
    mean /= static_cast<double>(x.size());
    double var = 0.0;
    for (double s : x) var += (s - mean) * (s - mean);
    const double sd = x.size() > 1 ? std::sqrt(var / static_cast<double>(x.size() - 1)) : 0.0;
    out.rows.push_back({values[key.first], row.first, std::to_string(x.size()), fmt::format("{:.9g}", mean),
                        fmt::format("{:.9g}", sd), fmt::format("{:.9g}", *std::min_element(x.begin(), x.end())),
                        fmt::format("{:.9g}", *std::max_element(x.begin(), x.end()))});
  }
  write_csv(dir / "summary.csv", out);
  return out.rows.size();
}

}  // namespace sonodem
