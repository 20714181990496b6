#pragma once
// Reading a case: a TOML file (toml++), then `--set key=value` overrides, then validation.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "io/case_def.hpp"

namespace sonodem {

// Parses TOML text into a CaseDef; every key must be in the schema. `source` names the file in
// messages. Does not run validate().
CaseDef parse_case_text(std::string_view text, std::string_view source);

// Reads the file, applies the overrides in order, validates. Throws ConfigError.
CaseDef load_case(const std::filesystem::path& file, const std::vector<std::string>& overrides = {});

}  // namespace sonodem
