// The one translation unit that includes toml++ (it compiles slowly).
#include "io/config.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>
#include <toml++/toml.h>

namespace sonodem {

namespace {

std::string where(std::string_view source, const toml::node& node) {
  const auto& b = node.source().begin;
  return b.line ? fmt::format("{}:{}: ", source, b.line) : fmt::format("{}: ", source);
}

void read_table(const toml::table& table, const std::string& prefix, CaseDef& def, std::string_view source) {
  for (auto&& [name, node] : table) {
    const std::string key = prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    if (const auto* sub = node.as_table()) {
      read_table(*sub, key, def, source);
      continue;
    }
    const KeySpec* spec = find_key(key);
    if (!spec) throw ConfigError(where(source, node) + unknown_key_message(key));
    Value value;
    if (auto v = node.value_exact<double>()) value = *v;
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
  read_table(table, "", def, source);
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
