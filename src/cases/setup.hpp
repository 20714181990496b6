#pragma once
// Turning a validated CaseDef into the simulation's physics. make_effects() is the one list of
// registered effects: a new effect is a new file in src/physics/ plus one line there.
#include "core/integrator.hpp"
#include "core/physics_set.hpp"
#include "io/case_def.hpp"
#include "physics/wake.hpp"

namespace sonodem {

Gas make_gas(const CaseDef& def);
AcousticField make_field(const CaseDef& def, const Gas& gas);
EffectList make_effects(const CaseDef& def, const Gas& gas, double wake_cutoff_m);
PhysicsSet make_physics(const CaseDef& def, double wake_cutoff_m);
IntegratorKind integrator_kind(const CaseDef& def);
// The integrator of integrator.scheme, chosen once here. max_step_drift_m: for the averaged
// scheme, the most a particle may drift per step (a share of a Verlet skin; 0 = no limit);
// wake_cutoff_m: r_c, to which integrator.corrector_reach is relative (0: no cutoff, every pair corrected).
std::unique_ptr<Integrator> make_integrator(const CaseDef& def, const PhysicsSet& physics, double max_step_drift_m = 0.0,
                                            double wake_cutoff_m = 0.0);
TangentialConvention tangential_convention(const CaseDef& def);

// Initial velocity of a lone particle on its periodic steady state at t = 0 (docs/model.md 9, 10):
// the integrated velocity v_int (in prescribed mode the deviation, which starts with settling only).
Vec3 initial_velocity(const PhysicsSet& physics, double radius_m, double density_kg_m3);

}  // namespace sonodem
