#pragma once
// Everything the simulation loop needs to know about the physics: the gas, the acoustic field,
// the drag law, the entrainment mode and the list of additive effects (docs/model.md sections 2-6).
#include "physics/acoustic_field.hpp"
#include "physics/body_forces.hpp"
#include "physics/drag.hpp"
#include "physics/effect.hpp"

namespace sonodem {

enum class EntrainmentMode { dynamic, prescribed };

// docs/model.md section 4, "Entrainment". The integrated velocity is v_int = v - q u_ac with q = 0 in
// dynamic and q = q_p in prescribed mode. The slip that sets the drag coefficient and the wake is
// (1 - q) u_ac + w - v_int; the gas velocity that v_int relaxes toward is u_ac + w in dynamic
// mode and w alone in prescribed mode (only the deviation from the imposed motion is integrated).
struct Entrainment {
  EntrainmentMode mode = EntrainmentMode::dynamic;
  double qp = 0.0;  // entrainment factor q_p [-], prescribed mode only

  double frame_factor() const { return mode == EntrainmentMode::prescribed ? qp : 0.0; }
  double target_factor() const { return mode == EntrainmentMode::prescribed ? 0.0 : 1.0; }
};

struct PhysicsSet {
  Gas gas;
  AcousticField field;
  Drag drag;
  Entrainment entrainment;
  BodyForceParams body;  // kept for the initial settling state; the force itself is an effect
  EffectList effects;
};

}  // namespace sonodem
