// The _sonodem extension module: version, the ConfigError exception, the schema, validation.
#include "bindings.hpp"

#include "cases/validation.hpp"
#include "io/case_def.hpp"

namespace sonodem::py {

namespace {

pyb::list schema_rows() {
  static const CaseDef defaults;
  pyb::list rows;
  for (const auto& s : case_schema()) {
    pyb::dict row;
    row["key"] = std::string(s.key);
    row["type"] = std::string(s.type_name());
    row["unit"] = std::string(s.unit);
    row["default"] = is_set(defaults, s) ? format_value(defaults, s) : "";
    std::vector<std::string> choices(s.choices.begin(), s.choices.end());
    row["accepted"] = !choices.empty() ? pyb::cast(choices) : pyb::cast(s.range.describe());
    row["doc"] = std::string(s.doc);
    rows.append(row);
  }
  return rows;
}

// Table 1 with one column t_sonodem_<key>_ms per experiment of table1_experiments(), as the header
// and the text rows.
pyb::tuple validation(const CaseDef& base, const CsvTable& table, const std::string& source) {
  CsvTable out;
  {
    pyb::gil_scoped_release release;
    out = run_table1_validation(base, table, source).output_table();
  }
  return pyb::make_tuple(out.header, out.rows);
}

}  // namespace

}  // namespace sonodem::py

PYBIND11_MODULE(_sonodem, m) {
  using namespace sonodem::py;
  m.doc() = "sonodem: discrete element simulation of acoustic agglomeration (compiled core)";
  m.attr("__version__") = SONODEM_VERSION;
  // Bad input raises sonodem.ConfigError, a ValueError with the command line's message.
  pyb::register_exception<sonodem::ConfigError>(m, "ConfigError", PyExc_ValueError);
  m.def("schema", &schema_rows, "Every case key: key, type, unit, default, accepted, doc.");
  bind_case(m);
  bind_pairs(m);
  bind_volume(m);
  m.def(
      "validation",
      [](const sonodem::CaseDef& base, std::vector<std::string> header, std::vector<std::vector<std::string>> rows,
         const std::string& source) {
        return validation(base, sonodem::CsvTable{std::move(header), std::move(rows)}, source);
      },
      pyb::arg("case"), pyb::arg("header"), pyb::arg("rows"), pyb::arg("source"));
}
