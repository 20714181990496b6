// Keys a case sets that it does not use (case_def.hpp: unused_keys). A key given for another
// scheme, case type or model is not an error (a base file may serve several of them through
// --set), but it must not pass silently: the user may believe it acts.
#include <fmt/format.h>

#include <functional>
#include <string_view>

#include "io/case_def.hpp"

namespace sonodem {

namespace {

struct Use {
  std::vector<std::string_view> keys;  // a key, or a prefix ending in '.'
  std::function<bool(const CaseDef&)> used;
  std::function<std::string(const CaseDef&)> why;  // the setting that leaves them unused
};

std::string quoted(const std::string& s) { return fmt::format("\"{}\"", s); }

const std::vector<Use>& uses() {
  static const std::vector<Use> table{
      {{"integrator.phase_points", "integrator.corrections", "integrator.predictor", "integrator.max_periods",
        "integrator.gap_fraction", "integrator.corrector_reach", "integrator.close_pair_points",
        "integrator.close_pair_sweep", "integrator.span_max_periods", "integrator.span_tolerance",
        "integrator.span_abs_tolerance", "integrator.span_coast", "integrator.state_class_width"},
       [](const CaseDef& d) { return d.integrator.scheme == "averaged"; },
       [](const CaseDef& d) { return "it applies to integrator.scheme = \"averaged\", and this case has " + quoted(d.integrator.scheme); }},
      {{"integrator.steps_per_period"},
       [](const CaseDef& d) { return d.integrator.scheme != "averaged"; },
       [](const CaseDef&) { return std::string("integrator.scheme = \"averaged\" steps by whole periods"); }},
      {{"integrator.corrector_reach"},
       [](const CaseDef& d) { return d.integrator.corrections > 0; },
       [](const CaseDef&) { return std::string("integrator.corrections = 0: there are no corrector passes"); }},
      {{"integrator.span_tolerance", "integrator.span_abs_tolerance", "integrator.span_coast"},
       [](const CaseDef& d) { return d.integrator.span_max_periods > 1; },
       [](const CaseDef&) { return std::string("integrator.span_max_periods = 1: the spans are off"); }},
      {{"integrator.span_coast"},
       [](const CaseDef& d) { return d.integrator.predictor == "history"; },
       [](const CaseDef&) { return std::string("coasting needs integrator.predictor = \"history\""); }},
      {{"pair."}, [](const CaseDef& d) { return d.is_pair(); },
       [](const CaseDef&) { return std::string("it applies to pair cases, and this is a volume case"); }},
      {{"output.trajectory_stride"}, [](const CaseDef& d) { return d.is_pair(); },
       [](const CaseDef&) { return std::string("it applies to pair cases, and this is a volume case"); }},
      {{"volume.", "output.interval", "output.histogram_interval", "output.histogram_bins", "output.vtk_interval",
        "run.checkpoint_every"},
       [](const CaseDef& d) { return !d.is_pair(); },
       [](const CaseDef&) { return std::string("it applies to volume cases, and this is a pair case"); }},
      {{"wake.model", "wake.first_order", "wake.tangential"},  // the cutoff serves the radiation pressure too
       [](const CaseDef& d) { return d.wake.enabled; },
       [](const CaseDef&) { return std::string("wake.enabled = false"); }},
      {{"wake.first_order"}, [](const CaseDef& d) { return d.wake.model == "streaming"; },
       [](const CaseDef& d) { return "it applies to wake.model = \"streaming\", and this case has " + quoted(d.wake.model); }},
      {{"wake.tangential"}, [](const CaseDef& d) { return d.wake.model == "quasi_steady"; },
       [](const CaseDef& d) { return "it applies to wake.model = \"quasi_steady\", and this case has " + quoted(d.wake.model); }},
      {{"radiation_pressure.model"}, [](const CaseDef& d) { return d.radiation_pressure.enabled; },
       [](const CaseDef&) { return std::string("radiation_pressure.enabled = false"); }},
      {{"entrainment.qp"}, [](const CaseDef& d) { return d.entrainment.mode == "prescribed"; },
       [](const CaseDef& d) { return "it applies to entrainment.mode = \"prescribed\", and this case has " + quoted(d.entrainment.mode); }},
      {{"body.g"}, [](const CaseDef& d) { return d.body.gravity || d.body.buoyancy; },
       [](const CaseDef&) { return std::string("body.gravity and body.buoyancy are both false"); }},
  };
  return table;
}

bool covers(const Use& u, std::string_view key) {
  for (const std::string_view k : u.keys)
    if (k.back() == '.' ? key.starts_with(k) : key == k) return true;
  return false;
}

}  // namespace

std::vector<std::string> unused_keys(const CaseDef& def) {
  static const CaseDef defaults;
  std::vector<std::string> out;
  for (const KeySpec& s : case_schema()) {
    const std::string value = format_value(def, s);
    if (value == format_value(defaults, s)) continue;  // not given, or given as the default
    for (const Use& u : uses()) {
      if (!covers(u, s.key) || u.used(def)) continue;
      out.push_back(fmt::format("{} = {} has no effect: {}", s.key, value, u.why(def)));
      break;
    }
  }
  return out;
}

}  // namespace sonodem
