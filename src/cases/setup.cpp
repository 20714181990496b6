#include "cases/setup.hpp"

#include <fmt/format.h>

#include "core/averaged_integrator.hpp"
#include "physics/body_forces.hpp"
#include "physics/radiation_pressure.hpp"
#include "physics/streaming_wake.hpp"

namespace sonodem {

Gas make_gas(const CaseDef& def) { return {def.gas.viscosity, def.gas.density, def.gas.sound_speed}; }

AcousticField make_field(const CaseDef& def, const Gas& gas) {
  AcousticParams p;
  p.frequency_hz = def.acoustic.frequency;
  p.u0_m_s = def.acoustic.u0 ? *def.acoustic.u0 : velocity_amplitude_from_spl(*def.acoustic.spl, gas);
  p.wave = def.acoustic.wave == "standing" ? WaveKind::standing : WaveKind::travelling;
  p.x0_m = def.acoustic.x0;
  return AcousticField(p, gas);
}

TangentialConvention tangential_convention(const CaseDef& def) {
  return def.wake.tangential == "oseen" ? TangentialConvention::oseen : TangentialConvention::paper;
}

EffectList make_effects(const CaseDef& def, const Gas& gas, double wake_cutoff_m) {
  EffectList effects;
  if (def.body.gravity || def.body.buoyancy)
    effects.push_back(std::make_unique<BodyForces>(BodyForceParams{def.body.gravity, def.body.buoyancy, def.body.g}, gas));
  if (def.wake.enabled && def.wake.model == "streaming")
    effects.push_back(std::make_unique<StreamingWake>(
        StreamingWakeParams{wake_cutoff_m, def.wake.first_order, default_streaming_table()}));
  else if (def.wake.enabled)
    effects.push_back(std::make_unique<Wake>(WakeParams{tangential_convention(def), wake_cutoff_m}));
  if (def.radiation_pressure.enabled) {
    auto rp = make_radiation_pressure(def.radiation_pressure.model, gas, 2.0 * kPi * def.acoustic.frequency, wake_cutoff_m);
    if (!rp) throw ConfigError(fmt::format("radiation_pressure.model = \"{}\" is not registered", def.radiation_pressure.model));
    effects.push_back(std::move(rp));
  }
  return effects;
}

PhysicsSet make_physics(const CaseDef& def, double wake_cutoff_m) {
  PhysicsSet ps;
  ps.gas = make_gas(def);
  ps.field = make_field(def, ps.gas);
  ps.drag = Drag::make(def.drag.law == "stokes" ? DragLaw::stokes : DragLaw::oseen, ps.gas);
  if (def.entrainment.mode == "prescribed") ps.entrainment = {EntrainmentMode::prescribed, def.entrainment.qp.value()};
  ps.body = {def.body.gravity, def.body.buoyancy, def.body.g};
  ps.effects = make_effects(def, ps.gas, wake_cutoff_m);
  return ps;
}

IntegratorKind integrator_kind(const CaseDef& def) {
  return def.integrator.scheme == "verlet" ? IntegratorKind::verlet : IntegratorKind::exponential;
}

std::unique_ptr<Integrator> make_integrator(const CaseDef& def, const PhysicsSet& physics, double max_step_drift_m,
                                            double wake_cutoff_m) {
  if (def.integrator.scheme != "averaged") return make_resolved_integrator(integrator_kind(def));
  AveragedParams p;
  p.phase_points = static_cast<int>(def.integrator.phase_points);
  p.max_periods = static_cast<int>(def.integrator.max_periods);
  p.gap_fraction = def.integrator.gap_fraction;
  p.corrections = static_cast<int>(def.integrator.corrections);
  p.predictor = def.integrator.predictor == "history" ? Predictor::history : Predictor::straight;
  p.state_class_width = def.state_class_width();
  p.close_pairs.points = static_cast<int>(def.integrator.close_pair_points);
  p.close_pairs.sweep_fraction = def.integrator.close_pair_sweep;
  p.max_step_drift_m = max_step_drift_m;
  if (def.integrator.corrector_reach > 0.0 && !(wake_cutoff_m > 0.0))
    throw ConfigError(fmt::format("integrator.corrector_reach = {} is a fraction of the wake cutoff r_c, which this case "
                                  "does not have (pair cases evaluate every pair in every pass); accepted here: 0",
                                  def.integrator.corrector_reach));
  p.corrector_reach_m = def.integrator.corrector_reach * wake_cutoff_m;
  p.spans.max_periods = static_cast<int>(def.integrator.span_max_periods);
  p.spans.relative_tolerance = def.integrator.span_tolerance;
  p.spans.absolute_tolerance_m_s = def.integrator.span_abs_tolerance;
  p.spans.coast = def.integrator.span_coast;
  return std::make_unique<AveragedIntegrator>(p, physics);
}

Vec3 initial_velocity(const PhysicsSet& ps, double radius_m, double density_kg_m3) {
  const double tau = relaxation_time(radius_m, density_kg_m3, ps.gas);
  double a_z = 0.0;  // body acceleration [m/s^2]
  if (ps.body.gravity) a_z -= ps.body.g;
  if (ps.body.buoyancy) a_z += ps.gas.density / density_kg_m3 * ps.body.g;
  const double vx = ps.entrainment.mode == EntrainmentMode::prescribed ? 0.0 : ps.field.lone_particle_velocity(0.0, tau);
  return {vx, 0.0, tau * a_z};  // tau a_z = -v_settle with both body forces on
}

}  // namespace sonodem
