// The one translation unit that includes toml++ (it compiles slowly).
#include "io/config.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <toml++/toml.h>

namespace sonodem {

namespace {

std::string where(std::string_view source, const toml::node& node) {
  const auto& b = node.source().begin;
  return b.line ? fmt::format("{}:{}: ", source, b.line) : fmt::format("{}: ", source);
}

// toml++ reads a float literal below the smallest double (1e-400) as 0 without a word; the
// literal is read again from the text to tell such a value from a real zero.
bool underflows(std::string_view text, const toml::node& node) {
  const auto& b = node.source().begin;
  if (!b.line || !b.column) return false;
  std::size_t pos = 0;
  for (std::uint32_t line = 1; line < b.line && pos != std::string_view::npos; ++line) {
    pos = text.find('\n', pos);
    if (pos != std::string_view::npos) ++pos;
  }
  if (pos == std::string_view::npos || pos + b.column - 1 >= text.size()) return false;
  std::string_view lit = text.substr(pos + b.column - 1);
  if (!lit.empty() && (lit.front() == '+' || lit.front() == '-')) lit.remove_prefix(1);
  double v = 0.0;
  return std::from_chars(lit.data(), lit.data() + lit.size(), v).ec == std::errc::result_out_of_range;
}

void read_table(const toml::table& table, const std::string& prefix, CaseDef& def, std::string_view source,
                std::string_view text) {
  for (auto&& [name, node] : table) {
    const std::string key = prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    if (const auto* sub = node.as_table()) {
      read_table(*sub, key, def, source, text);
      continue;
    }
    const KeySpec* spec = find_key(key);
    if (!spec) throw ConfigError(where(source, node) + unknown_key_message(key));
    Value value;
    if (auto v = node.value_exact<double>()) {
      if (std::fpclassify(*v) == FP_ZERO && underflows(text, node))
        throw ConfigError(fmt::format("{}{}: the value is beyond the range of a double (magnitude 1e-308 to 1e308); "
                                      "accepted {}", where(source, node), key, spec->range.describe()));
      value = *v;
    }
    else if (auto n = node.value_exact<std::int64_t>()) value = *n;
    else if (auto b = node.value_exact<bool>()) value = *b;
    else if (auto s = node.value_exact<std::string>()) value = *s;
    else
    {
      std::ostringstream got;
      got << node.type();
      throw ConfigError(fmt::format("{}{}: expected a {}, got a TOML {}", where(source, node), key, spec->type_name(),
                                    got.str()));
    }
    try {
      set_value(def, *spec, value);
    } catch (const ConfigError& e) {
      throw ConfigError(where(source, node) + e.what());
    }
  }
}

}  // namespace

CaseDef parse_case_text(std::string_view text, std::string_view source) {
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}:{}: invalid TOML: {}", source, e.source().begin.line, e.source().begin.column,
                                  e.description()));
  }
  CaseDef def;
  read_table(table, "", def, source, text);
  return def;
}

CaseDef load_case(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  std::ifstream in(file);
  if (!in) throw ConfigError(fmt::format("cannot open case file '{}': no such readable file", file.string()));
  std::ostringstream text;
  text << in.rdbuf();
  CaseDef def = parse_case_text(text.str(), file.string());
  for (const auto& o : overrides) apply_override(def, o);
  try {
    validate(def);
  } catch (const ConfigError& e) {
    throw ConfigError(fmt::format("{}: {}", file.string(), e.what()));
  }
  return def;
}

}  // namespace sonodem
