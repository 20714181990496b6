#pragma once
// The definition of a case: one plain struct per TOML section, with the documented defaults
// (Box2D-style "definition" structs). The schema in case_def.cpp names every key, its unit, its
// accepted range and its documentation; the parser, `--set`, `sonodem keys`, run.json and the
// docs all read that one table.
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace sonodem {

// Any input error: the message names the key, the value and what is accepted.
struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct CaseSection { std::string type = "pair"; };  // "pair" | "volume"

struct GasDef {
  double viscosity = 1.83e-5;  // eta [Pa s]
  double density = 1.2041;     // rho_g [kg/m^3]
  double sound_speed = 343.0;  // c [m/s]
};

struct AcousticDef {
  double frequency = 1400.0;        // f [Hz]
  std::optional<double> spl;        // sound pressure level [dB re 20 uPa]; exactly one of spl, u0
  std::optional<double> u0;         // velocity amplitude U0 [m/s]
  std::string wave = "travelling";  // "travelling" | "standing"
  double x0 = 0.0;                  // reference position of the long-wavelength field [m]
};

struct DragDef { std::string law = "oseen"; };  // "oseen" | "stokes"

struct EntrainmentDef {
  std::string mode = "dynamic";  // "dynamic" | "prescribed"
  std::optional<double> qp;      // entrainment factor q_p [-], prescribed mode
};

struct WakeDef {
  bool enabled = true;
  std::string model = "quasi_steady";  // "quasi_steady" (docs/model.md 5.1) | "streaming" (5.2)
  bool first_order = true;             // streaming model: include the oscillating part u1
  std::string tangential = "paper";  // "paper" (sigma = -1) | "oseen" (sigma = +1)
  double cutoff = 0.0;               // r_c [m]; 0 = no cutoff
  double cutoff_factor = 0.0;        // a: r_c = a R_pm for volume cases; 0 = use wake.cutoff
};

struct RadiationDef {
  bool enabled = false;
  std::string model = "viscous";  // "viscous" (docs/model.md 6.1) | "inviscid" (6.2)
};

struct BodyDef {
  bool gravity = true;
  bool buoyancy = true;
  double g = 9.81;  // [m/s^2]
};

struct IntegratorDef {
  std::string scheme = "exponential";  // "exponential" | "verlet" | "averaged"
  std::int64_t steps_per_period = 250;  // resolved schemes
  std::int64_t phase_points = 16;       // averaged: effect evaluations per step Q
  std::int64_t corrections = 3;         // averaged: corrector passes on the predicted path
  std::string predictor = "straight";   // averaged: "straight" | "history" (docs/averaged.md 2)
  std::int64_t max_periods = 64;        // averaged: periods per step at most
  double gap_fraction = 0.05;           // averaged: relative drift per step / smallest surface gap
  std::int64_t close_pair_points = 3;   // averaged: sub-points K per phase interval for close pairs (1: off)
  double close_pair_sweep = 0.2;        // averaged: close when the sweep per interval > this x closest distance
  std::int64_t span_max_periods = 1;   // averaged: longest per-particle span of the effects (1: off)
  double span_tolerance = 0.03;        // averaged: miss of the extrapolated drift at a span's end / |v_eff|
  double span_abs_tolerance = 1e-6;    // averaged: ... plus this [m/s]
  bool span_coast = true;              // averaged: inactive particles coast on their extrapolated chord
  double corrector_reach = 0.0;        // averaged: corrector passes re-evaluate pairs within this x r_c (0: all)
  // averaged: width in ln R of the size classes sharing a periodic state; default 0 (exact) for
  // pair cases, 1e-4 for volumes (state_class_width())
  std::optional<double> state_class_width;
};

struct RunDef {
  std::optional<double> t_end;      // [s]; default 0.5 for pair cases, 10 for volume cases
  std::int64_t seed = 1;
  double checkpoint_every = 600.0;  // wall-clock seconds between checkpoints (volume cases)
};

struct PairDef {
  double radius_1 = 4.0e-6;    // [m]
  double radius_2 = 4.0e-6;    // [m]
  double density_1 = 2400.0;   // [kg/m^3]
  double density_2 = 2400.0;   // [kg/m^3]
  double separation = 150e-6;  // r0, centre to centre [m]
  double angle = 0.0;          // theta0, from the acoustic axis in the x-z plane [deg]
};

struct VolumeDef {
  std::int64_t count = 333;           // N
  double concentration = 3.33e11;     // N0 [1/m^3]
  double radius_gm = 0.8e-6;          // geometric mean radius R_pm [m]
  double sigma_g = 1.3;               // geometric standard deviation [-]
  double density = 2236.66;           // [kg/m^3]
  double skin = 0.0;                  // Verlet skin [m]; 0 = automatic
};

struct OutputDef {
  std::int64_t trajectory_stride = 10;  // pair cases: one trajectory row every this many steps
  double interval = 0.01;               // volume time series [s of simulated time]
  double histogram_interval = 0.1;      // size distribution snapshots [s]
  std::int64_t histogram_bins = 30;
  double vtk_interval = 0.0;            // VTK snapshots [s]; 0 = off
};

struct CaseDef {
  CaseSection kind;
  GasDef gas;
  AcousticDef acoustic;
  DragDef drag;
  EntrainmentDef entrainment;
  WakeDef wake;
  RadiationDef radiation_pressure;
  BodyDef body;
  IntegratorDef integrator;
  RunDef run;
  PairDef pair;
  VolumeDef volume;
  OutputDef output;

  bool is_pair() const { return kind.type == "pair"; }
  double t_end() const { return run.t_end.value_or(is_pair() ? 0.5 : 10.0); }
  double state_class_width() const { return integrator.state_class_width.value_or(is_pair() ? 0.0 : 1e-4); }
};

// --- schema ------------------------------------------------------------------------------------
using FieldRef = std::variant<double*, std::int64_t*, bool*, std::string*, std::optional<double>*>;
using Value = std::variant<double, std::int64_t, bool, std::string>;

struct Range {
  double lo = -1e308, hi = 1e308;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const;
  std::string describe() const;
};

struct KeySpec {
  std::string_view key;
  FieldRef (*ref)(CaseDef&);
  std::string_view unit;
  std::string_view doc;
  Range range{};
  std::vector<std::string_view> choices{};
  std::string_view type_name() const;  // "number", "integer", "boolean", "string"
};

const std::vector<KeySpec>& case_schema();
const KeySpec* find_key(std::string_view key);  // nullptr when unknown
std::string unknown_key_message(std::string_view key);

// Sets a key from a typed value; throws ConfigError on type, range or choice errors.
void set_value(CaseDef& def, const KeySpec& spec, const Value& value);
// Applies a `key=value` override, the value parsed by the key's declared type.
void apply_override(CaseDef& def, std::string_view assignment);
// The value of a key in def ("" for an unset optional).
std::string format_value(const CaseDef& def, const KeySpec& spec);
bool is_set(const CaseDef& def, const KeySpec& spec);

// Cross-key checks (SPL and U0, prescribed entrainment, pair geometry, Verlet stability, limits).
void validate(const CaseDef& def);
// What a run can do (case_limits.cpp): at least one and at most kMaxSteps time steps, and output
// files of at most kMaxOutputRows rows and kMaxSnapshots VTK snapshots.
inline constexpr double kMaxSteps = 1e10;
inline constexpr double kMaxOutputRows = 1e8;
inline constexpr double kMaxSnapshots = 1e5;
void check_limits(const CaseDef& def);
// Refuses a velocity-Verlet step that is unstable for the smallest particle (docs/model.md 7).
void check_verlet_step(const CaseDef& def, double smallest_radius_m, double density_kg_m3);
// One tick of the clock [s]: dt = 1 / (f n) for the resolved schemes, the period 1 / f for the
// averaged one (its steps are whole periods).
double time_step(const CaseDef& def);

// The keys def sets to a value other than their default that it does not use (another scheme,
// case type or model: case_unused.cpp), each as "key = value has no effect: why". Not an error (a
// base file may serve several schemes through --set); the command line prints them as warnings.
std::vector<std::string> unused_keys(const CaseDef& def);

// Markdown table of every key (for `sonodem keys` and docs/configuration.md).
std::string describe_keys_markdown();
// The case as a complete TOML file, every key with its resolved value (run directories keep it,
// and `sonodem resume` reads it back).
std::string resolved_case_toml(const CaseDef& def);

}  // namespace sonodem
