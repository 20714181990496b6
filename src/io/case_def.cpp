#include "io/case_def.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fmt/format.h>

#include "physics/gas.hpp"

namespace sonodem {

namespace {
constexpr double kInf = 1e308;
Range closed(double lo, double hi) { return {lo, hi, false, false}; }
}  // namespace

#define FIELD(path) [](CaseDef& c) -> FieldRef { return &c.path; }

const std::vector<KeySpec>& case_schema() {
  static const std::vector<KeySpec> schema = {
      {"case.type", FIELD(kind.type), "", "Scenario: two particles or a 3D periodic volume.", {}, {"pair", "volume"}},
      {"gas.viscosity", FIELD(gas.viscosity), "Pa s", "Dynamic viscosity eta of the gas.", closed(1e-8, 100.0)},
      {"gas.density", FIELD(gas.density), "kg/m^3", "Gas density rho_g.", closed(1e-6, 1e4)},
      {"gas.sound_speed", FIELD(gas.sound_speed), "m/s", "Speed of sound c.", closed(1.0, 1e5)},
      {"acoustic.frequency", FIELD(acoustic.frequency), "Hz", "Sound frequency f.", closed(1e-3, 1e7)},
      {"acoustic.spl", FIELD(acoustic.spl), "dB", "Sound pressure level (re 20 uPa); exactly one of spl and u0.",
       {0.0, 220.0, true, false}},
      {"acoustic.u0", FIELD(acoustic.u0), "m/s", "Gas velocity amplitude U0; exactly one of spl and u0.",
       {0.0, 343.0, true, false}},
      {"acoustic.wave", FIELD(acoustic.wave), "", "Travelling or standing plane wave (antinode at x = 0).", {},
       {"travelling", "standing"}},
      {"acoustic.x0", FIELD(acoustic.x0), "m", "Position at which the long-wavelength field is evaluated.",
       closed(-1e6, 1e6)},
      {"drag.law", FIELD(drag.law), "", "Drag law: Stokes, or Oseen's correction 1 + 3 Re/16.", {}, {"oseen", "stokes"}},
      {"entrainment.mode", FIELD(entrainment.mode), "",
       "dynamic: oscillation from the equation of motion; prescribed: imposed q_p u_ac (pair cases).", {},
       {"dynamic", "prescribed"}},
      {"entrainment.qp", FIELD(entrainment.qp), "-", "Entrainment factor q_p for prescribed mode.", closed(0.0, 1.0)},
      {"wake.enabled", FIELD(wake.enabled), "", "Acoustic wake interaction (docs/model.md 5)."},
      {"wake.model", FIELD(wake.model), "",
       "quasi_steady: the paper's Oseen wake (5.1); streaming: the unsteady Navier-Stokes wake (5.2).", {},
       {"quasi_steady", "streaming"}},
      {"wake.first_order", FIELD(wake.first_order), "",
       "Streaming model: include the oscillating unsteady Stokes part u1 (false: the mean u_s alone)."},
      {"wake.tangential", FIELD(wake.tangential), "", "Tangential convention: paper (sigma = -1) or oseen (+1).", {},
       {"paper", "oseen"}},
      {"wake.cutoff", FIELD(wake.cutoff), "m", "Wake cutoff radius r_c; 0 = none.", closed(0.0, 10.0)},
      {"wake.cutoff_factor", FIELD(wake.cutoff_factor), "-",
       "Volume cases: r_c = a R_pm (the paper's a); 0 = use wake.cutoff.", closed(0.0, 1e7)},
      {"radiation_pressure.enabled", FIELD(radiation_pressure.enabled), "",
       "Mutual radiation pressure (docs/model.md 6); off in the paper's 3D runs."},
      {"radiation_pressure.model", FIELD(radiation_pressure.model), "",
       "viscous: the paper's form with dipole and twin-vortex sources (6.1); inviscid: the classical dipole form (6.2).",
       {}, {"viscous", "inviscid"}},
      {"body.gravity", FIELD(body.gravity), "", "Gravity -m g e_z."},
      {"body.buoyancy", FIELD(body.buoyancy), "", "Buoyancy +rho_g V g e_z."},
      {"body.g", FIELD(body.g), "m/s^2", "Gravitational acceleration.", closed(0.0, 1e4)},
      {"integrator.scheme", FIELD(integrator.scheme), "",
       "Time integrator: resolved (docs/model.md 7) or period-averaged (docs/averaged.md).", {},
       {"exponential", "verlet", "averaged"}},
      {"integrator.steps_per_period", FIELD(integrator.steps_per_period), "-", "Time steps per acoustic period n.",
       closed(4, 1e7)},
      {"integrator.phase_points", FIELD(integrator.phase_points), "-",
       "Averaged scheme: phase points Q per period at which the effects are evaluated.", closed(2, 4096)},
      {"integrator.corrections", FIELD(integrator.corrections), "-",
       "Averaged scheme: corrector passes, each re-evaluating the effects on the path the last pass predicted.",
       closed(0, 16)},
      {"integrator.predictor", FIELD(integrator.predictor), "",
       "Averaged scheme: the first evaluation of a step on the straight drift (straight) or on the path of the "
       "previous step's last period (history).",
       {}, {"straight", "history"}},
      {"integrator.max_periods", FIELD(integrator.max_periods), "-", "Averaged scheme: periods per step at most.",
       closed(1, 1e6)},
      {"integrator.gap_fraction", FIELD(integrator.gap_fraction), "-",
       "Averaged scheme: a step's relative drift of a pair at most this fraction of its surface gap.",
       {0.0, 1.0, true, false}},
      {"integrator.corrector_reach", FIELD(integrator.corrector_reach), "-",
       "Averaged scheme, volumes: the corrector passes evaluate again only the pairs closer than this fraction "
       "of the wake cutoff r_c at the step start, the farther pairs' part held from the step's first "
       "evaluation (0: every pair in every pass; docs/averaged.md 2).",
       {0.0, 1.0, false, true}},
      {"integrator.close_pair_points", FIELD(integrator.close_pair_points), "-",
       "Averaged scheme: pairs that oscillate past each other close by are evaluated at this many sub-points of "
       "each phase interval, their particles integrated over them (1: off; docs/averaged.md 2).",
       closed(1, 64)},
      {"integrator.close_pair_sweep", FIELD(integrator.close_pair_sweep), "-",
       "Averaged scheme: a pair is close when its relative oscillation sweeps more than this fraction of its "
       "closest distance within one phase interval.",
       {0.0, 100.0, true, false}},
      {"integrator.span_max_periods", FIELD(integrator.span_max_periods), "-",
       "Averaged scheme: per-particle spans. A particle whose effects change slowly is evaluated only every "
       "span periods, with its effects extrapolated from its last two evaluations in between; this is the "
       "longest span (1: every particle at every step; docs/averaged.md 3).",
       closed(1, 1e6)},
      {"integrator.span_tolerance", FIELD(integrator.span_tolerance), "-",
       "Averaged scheme: the spans keep the miss of the extrapolated effects at the end of a span, measured "
       "in the drift they drive (v_eff, the period mean of w + F / 6 pi eta R), below this fraction of "
       "|v_eff| plus span_abs_tolerance.",
       {0.0, 10.0, true, false}},
      {"integrator.span_abs_tolerance", FIELD(integrator.span_abs_tolerance), "m/s",
       "Averaged scheme: the part of the spans' allowed miss that does not scale with |v_eff| (see "
       "span_tolerance).",
       closed(0.0, 1.0)},
      {"integrator.span_coast", FIELD(integrator.span_coast), "",
       "Averaged scheme with spans: a particle between its evaluations (and not in a close pair) coasts: "
       "its displacement over the period is extrapolated from its last two integrations instead of "
       "integrated (false: integrated with its extrapolated effects). With the history predictor only."},
      {"integrator.state_class_width", FIELD(integrator.state_class_width), "-",
       "Averaged scheme: width in ln(radius) of the size classes whose particles share one lone periodic state "
       "(0: one state per radius; default 0 for pair cases, 1e-4 for volumes).",
       closed(0.0, 0.01)},
      {"run.t_end", FIELD(run.t_end), "s", "Simulated time; pair cases give up then (default 0.5; volume 10).",
       {0.0, 1e9, true, false}},
      {"run.seed", FIELD(run.seed), "-", "Random seed (volume positions and radii).", closed(0, 9.2e18)},
      {"run.checkpoint_every", FIELD(run.checkpoint_every), "s", "Wall time between checkpoints (volume).", {0.0, 1e9, true, false}},
      {"pair.radius_1", FIELD(pair.radius_1), "m", "Radius of particle 1 (at the origin).", closed(1e-9, 0.01)},
      {"pair.radius_2", FIELD(pair.radius_2), "m", "Radius of particle 2.", closed(1e-9, 0.01)},
      {"pair.density_1", FIELD(pair.density_1), "kg/m^3", "Density of particle 1.", closed(1e-2, 1e5)},
      {"pair.density_2", FIELD(pair.density_2), "kg/m^3", "Density of particle 2.", closed(1e-2, 1e5)},
      {"pair.separation", FIELD(pair.separation), "m", "Initial centre distance r0 (> R1 + R2).", {0.0, 1.0, true, false}},
      {"pair.angle", FIELD(pair.angle), "deg", "Initial angle theta0 of the line of centres to the acoustic axis (x-z).",
       closed(-180.0, 180.0)},
      {"volume.count", FIELD(volume.count), "-", "Number of particles N.", closed(1, 5e7)},
      {"volume.concentration", FIELD(volume.concentration), "1/m^3", "Initial number concentration N0.", closed(1.0, 1e22)},
      {"volume.radius_gm", FIELD(volume.radius_gm), "m", "Geometric mean radius R_pm of the lognormal.", closed(1e-9, 0.01)},
      {"volume.sigma_g", FIELD(volume.sigma_g), "-", "Geometric standard deviation (1 = monodisperse).",
       closed(1.0, 10.0)},
      {"volume.density", FIELD(volume.density), "kg/m^3", "Particle density.", closed(1e-2, 1e5)},
      {"volume.skin", FIELD(volume.skin), "m", "Verlet-list skin; 0 = automatic, max(0.1 r_c, 0.4 U0/omega).", closed(0.0, 10.0)},
      {"output.trajectory_stride", FIELD(output.trajectory_stride), "steps", "Pair trajectory: a row every n steps.",
       closed(1, 1e9)},
      {"output.interval", FIELD(output.interval), "s", "Volume time series interval (simulated time).", {0.0, 1e9, true, false}},
      {"output.histogram_interval", FIELD(output.histogram_interval), "s", "Size distribution snapshot interval.",
       {0.0, 1e9, true, false}},
      {"output.histogram_bins", FIELD(output.histogram_bins), "-", "Logarithmic radius bins.", closed(1, 10000)},
      {"output.vtk_interval", FIELD(output.vtk_interval), "s", "VTK snapshot interval; 0 = off.", closed(0.0, 1e9)},
  };
  return schema;
}
#undef FIELD

bool Range::contains(double v) const {
  if (!std::isfinite(v)) return false;
  if (lo_open ? !(v > lo) : !(v >= lo)) return false;
  if (hi_open ? !(v < hi) : !(v <= hi)) return false;
  return true;
}

std::string Range::describe() const {
  const bool has_lo = lo > -kInf, has_hi = hi < kInf;
  if (has_lo && has_hi) return fmt::format("{}{:g}, {:g}{}", lo_open ? "(" : "[", lo, hi, hi_open ? ")" : "]");
  if (has_lo) return fmt::format("{} {:g}", lo_open ? ">" : ">=", lo);
  if (has_hi) return fmt::format("{} {:g}", hi_open ? "<" : "<=", hi);
  return "any finite number";
}

std::string_view KeySpec::type_name() const {
  static CaseDef probe;
  const FieldRef f = ref(probe);
  switch (f.index()) {
    case 0: case 4: return "number";
    case 1: return "integer";
    case 2: return "boolean";
    default: return "string";
  }
}

const KeySpec* find_key(std::string_view key) {
  for (const auto& s : case_schema())
    if (s.key == key) return &s;
  return nullptr;
}

namespace {
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] != b[j - 1] ? 1u : 0u)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string unit_suffix(const KeySpec& s) { return s.unit.empty() || s.unit == "-" ? "" : fmt::format(" ({})", s.unit); }

std::string choices_text(const KeySpec& s) {
  std::string out;
  for (std::size_t i = 0; i < s.choices.size(); ++i) out += fmt::format("{}\"{}\"", i ? ", " : "", s.choices[i]);
  return out;
}

std::string value_text(const Value& v) {
  return std::visit([](const auto& x) -> std::string {
    using T = std::decay_t<decltype(x)>;
    if constexpr (std::is_same_v<T, std::string>) return fmt::format("\"{}\"", x);
    else if constexpr (std::is_same_v<T, bool>) return x ? "true" : "false";
    else return fmt::format("{}", x);
  }, v);
}

[[noreturn]] void type_error(const KeySpec& s, const Value& v) {
  throw ConfigError(fmt::format("{} = {}: expected {}{}", s.key, value_text(v),
                                s.type_name() == "integer" ? "an integer" : "a " + std::string(s.type_name()),
                                unit_suffix(s)));
}

void check_range(const KeySpec& s, double v, const Value& shown) {
  if (!std::isfinite(v))
    throw ConfigError(fmt::format("{} = {} is not a finite number: accepted {}{}", s.key, value_text(shown),
                                  s.range.describe(), unit_suffix(s)));
  if (!s.range.contains(v))
    throw ConfigError(fmt::format("{} = {} is out of range: accepted {}{}", s.key, value_text(shown), s.range.describe(),
                                  unit_suffix(s)));
}
// A --set number: an integer (for integer keys) or a double. A literal beyond the range of a
// double (1e400, 1e-400) is an error, never a silent 0 or infinity.
Value parse_number(const KeySpec& s, std::string_view text) {
  const bool integer = s.type_name() == "integer";
  std::string_view digits = text;
  if (digits.starts_with('+')) digits.remove_prefix(1);  // TOML allows +5
  const bool signed_twice = digits.size() != text.size() && (digits.starts_with('+') || digits.starts_with('-'));
  const char *b = digits.data(), *e = digits.data() + digits.size();
  std::int64_t n = 0;
  if (integer && !signed_twice) {
    const auto r = std::from_chars(b, e, n);
    if (r.ptr == e && r.ec == std::errc()) return n;
  }
  double d = 0.0;
  const auto r = signed_twice ? std::from_chars_result{b, std::errc::invalid_argument} : std::from_chars(b, e, d);
  if (r.ec == std::errc::result_out_of_range && r.ptr == e)
    throw ConfigError(fmt::format("--set {}={}: the value is beyond the range of a double (magnitude 1e-308 to "
                                  "1e308); accepted {}{}", s.key, text, s.range.describe(), unit_suffix(s)));
  if (digits.empty() || r.ec != std::errc() || r.ptr != e)
    throw ConfigError(fmt::format("--set {}={}: expected {}{}", s.key, text, integer ? "an integer" : "a number",
                                  unit_suffix(s)));
  return d;
}
}  // namespace

std::string unknown_key_message(std::string_view key) {
  std::string best;
  std::size_t best_d = 4;
  for (const auto& s : case_schema()) {
    const std::size_t d = edit_distance(key, s.key);
    if (d < best_d) { best_d = d; best = s.key; }
  }
  if (best.empty() && !key.empty())  // an abbreviation: 'acoustic.freq'
    for (const auto& s : case_schema())
      if (s.key.starts_with(key)) { best = s.key; break; }
  return fmt::format("unknown key '{}'{}; `sonodem keys` lists the accepted keys", key,
                     best.empty() ? "" : fmt::format(" (did you mean '{}'?)", best));
}

void set_value(CaseDef& def, const KeySpec& s, const Value& value) {
  std::visit([&](auto* field) {
    using F = std::remove_pointer_t<decltype(field)>;
    if constexpr (std::is_same_v<F, double> || std::is_same_v<F, std::optional<double>>) {
      double v;
      if (const auto* d = std::get_if<double>(&value)) v = *d;
      else if (const auto* n = std::get_if<std::int64_t>(&value)) v = static_cast<double>(*n);
      else type_error(s, value);
      check_range(s, v, value);
      *field = v;
    } else if constexpr (std::is_same_v<F, std::int64_t>) {
      std::int64_t n = 0;
      if (const auto* i = std::get_if<std::int64_t>(&value)) {
        n = *i;
      } else if (const auto* d = std::get_if<double>(&value); d && std::isfinite(*d) && std::trunc(*d) == *d) {
        // An integral float (1e7, 250.0) is an integer; the range check below keeps it within int64.
        check_range(s, *d, value);
        n = static_cast<std::int64_t>(*d);
      } else {
        type_error(s, value);
      }
      check_range(s, static_cast<double>(n), value);
      *field = n;
    } else if constexpr (std::is_same_v<F, bool>) {
      const auto* b = std::get_if<bool>(&value);
      if (!b) type_error(s, value);
      *field = *b;
    } else {
      const auto* str = std::get_if<std::string>(&value);
      if (!str) type_error(s, value);
      if (!s.choices.empty() && std::find(s.choices.begin(), s.choices.end(), *str) == s.choices.end())
        throw ConfigError(fmt::format("{} = \"{}\" is not accepted: choose one of {}", s.key, *str, choices_text(s)));
      *field = *str;
    }
  }, s.ref(def));
}

void apply_override(CaseDef& def, std::string_view assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0)
    throw ConfigError(fmt::format("--set '{}': expected key=value", assignment));
  const std::string_view key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  const KeySpec* s = find_key(key);
  if (!s) throw ConfigError("--set: " + unknown_key_message(key));
  const std::string_view type = s->type_name();
  Value v = std::string(text);
  if (type == "number" || type == "integer") {
    v = parse_number(*s, text);
  } else if (type == "boolean") {
    if (text == "true") v = true;
    else if (text == "false") v = false;
    else throw ConfigError(fmt::format("--set {}={}: expected true or false", key, text));
  } else if (text.size() >= 2 && (text.front() == '"' || text.front() == '\'') && text.back() == text.front()) {
    v = std::string(text.substr(1, text.size() - 2));  // quotes are optional
  }
  set_value(def, *s, v);
}

bool is_set(const CaseDef& def, const KeySpec& s) {
  const FieldRef f = s.ref(const_cast<CaseDef&>(def));  // ref() only takes an address
  if (auto* const* o = std::get_if<std::optional<double>*>(&f)) return (*o)->has_value();
  return true;
}

std::string format_value(const CaseDef& def, const KeySpec& s) {
  CaseDef& d = const_cast<CaseDef&>(def);
  return std::visit([](auto* field) -> std::string {
    using F = std::remove_pointer_t<decltype(field)>;
    if constexpr (std::is_same_v<F, std::optional<double>>) return field->has_value() ? fmt::format("{}", **field) : "";
    else if constexpr (std::is_same_v<F, std::string>) return fmt::format("\"{}\"", *field);
    else if constexpr (std::is_same_v<F, bool>) return *field ? "true" : "false";
    else return fmt::format("{}", *field);
  }, s.ref(d));
}

double time_step(const CaseDef& def) {
  if (def.integrator.scheme == "averaged") return 1.0 / def.acoustic.frequency;
  return 1.0 / (def.acoustic.frequency * static_cast<double>(def.integrator.steps_per_period));
}

void check_verlet_step(const CaseDef& def, double radius_m, double density_kg_m3) {
  if (def.integrator.scheme != "verlet") return;
  const Gas gas{def.gas.viscosity, def.gas.density, def.gas.sound_speed};
  const double tau = relaxation_time(radius_m, density_kg_m3, gas);
  const double dt = time_step(def);
  if (dt < 2.0 * tau) return;
  const auto n_min = static_cast<std::int64_t>(std::floor(1.0 / (def.acoustic.frequency * 2.0 * tau))) + 1;
  throw ConfigError(fmt::format(
      "integrator.scheme = \"verlet\" with integrator.steps_per_period = {}: dt = {:.4g} s is unstable for the "
      "smallest particle (radius {:.4g} m, tau = {:.4g} s); velocity Verlet needs dt < 2 tau = {:.4g} s, i.e. "
      "integrator.steps_per_period >= {}, or use integrator.scheme = \"exponential\"",
      def.integrator.steps_per_period, dt, radius_m, tau, 2.0 * tau, n_min));
}

void validate(const CaseDef& def) {
  check_limits(def);
  const auto& a = def.acoustic;
  if (a.spl && a.u0)
    throw ConfigError(fmt::format("acoustic.spl = {} and acoustic.u0 = {} are both given: give exactly one", *a.spl, *a.u0));
  if (!a.spl && !a.u0) throw ConfigError("neither acoustic.spl nor acoustic.u0 is given: give exactly one");
  const bool prescribed = def.entrainment.mode == "prescribed";
  if (prescribed && !def.is_pair())
    throw ConfigError("entrainment.mode = \"prescribed\" is accepted for pair cases only (case.type = \"pair\")");
  if (prescribed && !def.entrainment.qp)
    throw ConfigError("entrainment.mode = \"prescribed\" needs entrainment.qp, the entrainment factor in [0, 1]");
  if (!def.is_pair() && def.wake.enabled && def.wake.cutoff_factor <= 0.0 && def.wake.cutoff <= 0.0)
    throw ConfigError("a volume case with the wake needs a cutoff: wake.cutoff_factor (a, r_c = a R_pm) > 0 or "
                      "wake.cutoff (m) > 0");
  if (def.is_pair() && def.wake.cutoff_factor > 0.0)
    throw ConfigError(fmt::format("wake.cutoff_factor = {} is for volume cases; pair cases take wake.cutoff (m)",
                                  def.wake.cutoff_factor));
  if (def.is_pair()) {
    const auto& p = def.pair;
    if (p.separation <= p.radius_1 + p.radius_2)
      throw ConfigError(fmt::format("pair.separation = {} m: the particles would start in contact; accepted > "
                                    "pair.radius_1 + pair.radius_2 = {} m", p.separation, p.radius_1 + p.radius_2));
    const bool first_smaller = p.radius_1 * p.radius_1 * p.density_1 <= p.radius_2 * p.radius_2 * p.density_2;
    check_verlet_step(def, first_smaller ? p.radius_1 : p.radius_2, first_smaller ? p.density_1 : p.density_2);
  }
}

std::string describe_keys_markdown() {
  static const CaseDef defaults;
  std::string out = "| key | type | unit | default | accepted | meaning |\n|---|---|---|---|---|---|\n";
  for (const auto& s : case_schema()) {
    const std::string def = is_set(defaults, s) ? format_value(defaults, s) : "(unset)";
    const std::string accepted = !s.choices.empty() ? choices_text(s)
                                 : (s.type_name() == "number" || s.type_name() == "integer") ? s.range.describe()
                                 : s.type_name() == "boolean" ? "true, false" : "any";
    out += fmt::format("| `{}` | {} | {} | {} | {} | {} |\n", s.key, s.type_name(), s.unit.empty() ? "" : s.unit, def,
                       accepted, s.doc);
  }
  return out;
}

std::string resolved_case_toml(const CaseDef& def) {
  std::string out = "# Resolved case: every key with the value this run used.\n";
  std::string section;
  for (const auto& s : case_schema()) {
    if (!is_set(def, s)) continue;
    const std::string_view key = s.key;
    const auto dot = key.find('.');
    const std::string sec(key.substr(0, dot));
    if (sec != section) {
      out += fmt::format("\n[{}]\n", sec);
      section = sec;
    }
    out += fmt::format("{} = {}\n", key.substr(dot + 1), format_value(def, s));
  }
  return out;
}

}  // namespace sonodem
