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
      {"model", "docs/model.md (Maknickas, Markauskas and Kacianauskas 2016, as specified)"},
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
  // Written beside and renamed, so that a full disk leaves the previous run.json, not half of one.
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << doc.dump(2, ' ', false, json::error_handler_t::replace) << '\n';
    out.close();
    if (!out) {
      std::filesystem::remove(tmp);
      throw std::runtime_error("cannot write '" + file.string() + "' (disk full?)");
    }
  }
  std::filesystem::rename(tmp, file);
}

}  // namespace sonodem
