// sonodem.Case: a CaseDef with the command line's schema, defaults, types and messages.
#include <fmt/format.h>

#include "bindings.hpp"
#include "io/case_def.hpp"
#include "io/config.hpp"

namespace sonodem::py {

namespace {

const KeySpec& spec_of(const std::string& key) {
  const KeySpec* s = find_key(key);
  if (!s) throw ConfigError(unknown_key_message(key));
  return *s;
}

// A Python value as the schema's Value (numpy scalars as their Python equivalents); None unsets an
// optional key.
void assign(CaseDef& def, const std::string& key, pyb::handle value) {
  const KeySpec& s = spec_of(key);
  pyb::object v = pyb::reinterpret_borrow<pyb::object>(value);
  if (pyb::isinstance(v, pyb::module_::import("numpy").attr("generic"))) v = v.attr("item")();
  if (v.is_none()) {
    FieldRef field = s.ref(def);
    auto* const* opt = std::get_if<std::optional<double>*>(&field);
    if (!opt) throw ConfigError(fmt::format("{} = None: only an optional key can be unset", key));
    (*opt)->reset();
    return;
  }
  Value out;
  if (pyb::isinstance<pyb::bool_>(v)) out = v.cast<bool>();
  else if (pyb::isinstance<pyb::int_>(v)) {
    try {
      out = v.cast<std::int64_t>();
    } catch (const pyb::cast_error&) {
      throw ConfigError(fmt::format("{} = {}: does not fit a 64-bit integer", key, pyb::str(v).cast<std::string>()));
    }
  } else if (pyb::isinstance<pyb::float_>(v)) out = v.cast<double>();
  else if (pyb::isinstance<pyb::str>(v)) out = v.cast<std::string>();
  else
    throw ConfigError(fmt::format("{} = {}: expected a {}", key, pyb::repr(v).cast<std::string>(), s.type_name()));
  set_value(def, s, out);
}

// {"acoustic": {"frequency": 700}} and {"acoustic.frequency": 700} alike, in order.
void assign_all(CaseDef& def, const pyb::dict& values, const std::string& prefix) {
  for (auto [k, v] : values) {
    const std::string key = prefix + pyb::str(k).cast<std::string>();
    if (pyb::isinstance<pyb::dict>(v)) assign_all(def, v.cast<pyb::dict>(), key + ".");
    else assign(def, key, v);
  }
}

pyb::object value_of(const CaseDef& def, const KeySpec& s) {
  return std::visit([](auto* field) -> pyb::object {
    using F = std::remove_pointer_t<decltype(field)>;
    if constexpr (std::is_same_v<F, std::optional<double>>) return field->has_value() ? pyb::cast(**field) : pyb::none();
    else return pyb::cast(*field);
  }, s.ref(const_cast<CaseDef&>(def)));
}

pyb::dict to_dict(const CaseDef& def, bool flat) {
  pyb::dict out;
  for (const auto& s : case_schema()) {
    if (!is_set(def, s)) continue;
    const std::string key(s.key);
    if (flat) {
      out[key.c_str()] = value_of(def, s);
      continue;
    }
    const auto dot = key.find('.');
    const std::string section = key.substr(0, dot), name = key.substr(dot + 1);
    if (!out.contains(section)) out[section.c_str()] = pyb::dict();
    out[section.c_str()].cast<pyb::dict>()[name.c_str()] = value_of(def, s);
  }
  return out;
}

// Applies the values and validates; on any error def is left as it was.
void update(CaseDef& def, const pyb::dict& values) {
  CaseDef next = def;
  assign_all(next, values, "");
  validate(next);
  def = std::move(next);
}

}  // namespace

void bind_case(pyb::module_& m) {
  pyb::class_<CaseDef>(m, "Case", R"doc(A case: every key of `sonodem keys`, with its defaults.

Case(values) takes a nested dict ({"acoustic": {"frequency": 700}}) or dotted keys
({"acoustic.frequency": 700}), applies them over the defaults and validates, like a case file.
Bad keys or values raise sonodem.ConfigError (a ValueError) with the command line's message.)doc")
      .def(pyb::init([](const pyb::object& values) {
             CaseDef def;
             update(def, values.is_none() ? pyb::dict() : values.cast<pyb::dict>());
             return def;
           }),
           pyb::arg("values") = pyb::none())
      .def_static(
          "load",
          [](const std::filesystem::path& path, const std::vector<std::string>& overrides) {
            return load_case(path, overrides);
          },
          pyb::arg("path"), pyb::arg("overrides") = std::vector<std::string>{},
          "Reads a case file (TOML) with `--set`-style overrides \"key=value\", then validates.")
      .def(
          "set", [](CaseDef& def, const std::string& key, const pyb::object& value) {
            pyb::dict d;
            d[key.c_str()] = value;
            update(def, d);
          },
          pyb::arg("key"), pyb::arg("value"),
          "Sets one key (None unsets an optional key) and validates; the case is unchanged on error.")
      .def("update", &update, pyb::arg("values"),
           "Sets several keys (nested or dotted), then validates once; the case is unchanged on error.")
      .def("get", [](const CaseDef& def, const std::string& key) { return value_of(def, spec_of(key)); }, pyb::arg("key"))
      .def("__getitem__", [](const CaseDef& def, const std::string& key) { return value_of(def, spec_of(key)); })
      .def("__setitem__", [](CaseDef& def, const std::string& key, const pyb::object& value) {
        pyb::dict d;
        d[key.c_str()] = value;
        update(def, d);
      })
      .def("to_dict", &to_dict, pyb::arg("flat") = false,
           "Every set key: nested by section, or flat with dotted keys.")
      .def("to_toml", &resolved_case_toml, "The resolved case file, as a run directory's case.toml.")
      .def("copy", [](const CaseDef& def) { return def; })
      .def("__copy__", [](const CaseDef& def) { return def; })
      .def("__deepcopy__", [](const CaseDef& def, const pyb::dict&) { return def; })
      .def("__eq__", [](const CaseDef& a, const CaseDef& b) { return resolved_case_toml(a) == resolved_case_toml(b); })
      .def(pyb::pickle([](const CaseDef& def) { return resolved_case_toml(def); },
                       [](const std::string& text) {
                         CaseDef def = parse_case_text(text, "pickled case");
                         validate(def);
                         return def;
                       }))
      .def_property_readonly("type", [](const CaseDef& def) { return def.kind.type; }, "\"pair\" or \"volume\"")
      .def_property_readonly("t_end", &CaseDef::t_end, "Simulated time [s] (run.t_end or its default).")
      .def_property_readonly("dt", &time_step, "Time step dt = 1 / (f n) [s].")
      .def("__repr__", [](const CaseDef& def) {
        const auto spl = def.acoustic.spl ? fmt::format("spl={} dB", *def.acoustic.spl)
                                          : fmt::format("u0={} m/s", def.acoustic.u0.value_or(0.0));
        return fmt::format("<sonodem.Case {}: f={} Hz, {}, t_end={} s>", def.kind.type, def.acoustic.frequency, spl,
                           def.t_end());
      });
}

}  // namespace sonodem::py
