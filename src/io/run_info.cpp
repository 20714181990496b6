#include "io/run_info.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <variant>

namespace sonodem {

void write_run_json(const std::filesystem::path& file, const CaseDef& def, const RunInfo& info) {
  using nlohmann::json;
  json config = json::object();
  for (const auto& spec : case_schema()) {
    json value;
    std::visit([&](auto* field) {
      using F = std::remove_pointer_t<decltype(field)>;
      if constexpr (std::is_same_v<F, std::optional<double>>) value = field->has_value() ? json(**field) : json(nullptr);
      else value = *field;
    }, spec.ref(const_cast<CaseDef&>(def)));
    config[std::string(spec.key)] = value;
  }
  json derived = json::object();
  for (const auto& [name, v] : info.derived) derived[name] = v;
  const json doc = {
      {"program", "sonodem"},
      {"version", SONODEM_VERSION},
      {"model", "MODEL.md (Maknickas, Markauskas and Kacianauskas 2016, as specified)"},
      {"conventions",
       {{"wake.tangential", def.wake.tangential},
        {"drag.law", def.drag.law},
        {"entrainment.mode", def.entrainment.mode},
        {"integrator.scheme", def.integrator.scheme},
        {"acoustic.wave", def.acoustic.wave},
        {"boundaries", def.is_pair() ? "open" : "periodic"}}},
      {"config", config},
      {"derived", derived},
      {"status", info.status},
  };
  std::ofstream(file) << doc.dump(2) << '\n';
}

}  // namespace sonodem
