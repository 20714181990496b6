#pragma once
// Gravity and buoyancy (docs/model.md section 3): F_g = -m g e_z, F_b = +rho_g V g e_z.
#include "physics/effect.hpp"

namespace sonodem {

struct BodyForceParams {
  bool gravity = true;
  bool buoyancy = true;
  double g = 9.81;  // [m/s^2]
};

class BodyForces final : public Effect {
 public:
  BodyForces(const BodyForceParams& p, const Gas& gas) : params_(p), gas_density_(gas.density) {}
  std::string_view name() const override { return "body_forces"; }
  void accumulate(const EffectContext& ctx, EffectSums& sums) const override {
    const Particles& p = ctx.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double volume = p.volume(i);  // [m^3]
      double fz = 0.0;
      if (params_.gravity) fz -= p.density[i] * volume * params_.g;
      if (params_.buoyancy) fz += gas_density_ * volume * params_.g;
      sums.fz[i] += fz;
    }
  }

 private:
  BodyForceParams params_;
  double gas_density_;  // [kg/m^3]
};

}  // namespace sonodem
