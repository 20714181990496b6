#pragma once
// Acoustic wake (docs/model.md section 5, paper Eqs. 13-16): particle j, slipping with U_j relative
// to the unperturbed gas, carries an Oseen far field that perturbs the gas velocity at i:
//
//   r = x_i - x_j, e_U = U_j/|U_j|, cos_t = e_r . e_U, k = |U_j|/(2 nu)
//   A0 = (3/2) nu R_j (1 + 3 R_j |U_j| / (8 nu))  (Oseen drag; (3/2) nu R_j with Stokes drag)
//   E  = exp(-k r (1 - cos_t))
//   w_r = (A0/r^2) [1 - E (1 + k r (1 + cos_t))]
//   w   = w_r e_r + sigma (A0 k E / r) (cos_t e_r - e_U)
//
// sigma = -1 is the "paper" tangential convention (reproduces Table 1), +1 the divergence-free
// "oseen" one. theta = 0 is straight downstream of j.
#include <cmath>
#include <vector>

#include "core/aligned.hpp"
#include "core/fast_expm1.hpp"

#include "physics/effect.hpp"

namespace sonodem {

enum class TangentialConvention { paper, oseen };

inline double tangential_sign(TangentialConvention c) { return c == TangentialConvention::oseen ? 1.0 : -1.0; }

// Below this slip speed [m/s] a particle carries no wake (docs/model.md section 5).
inline constexpr double kMinWakeSlip = 1e-12;

// What the far field needs of the source particle j.
struct WakeSource {
  Vec3 e_u;        // unit slip direction (zero when inactive)
  double k = 0.0;  // |U_j| / (2 nu) [1/m]
  double a0 = 0.0; // A0 [m^3/s]; zero when |U_j| < kMinWakeSlip
};

inline WakeSource make_wake_source(const Vec3& slip_m_s, double radius_m, const Drag& drag) {
  const double speed = norm(slip_m_s);
  if (!(speed >= kMinWakeSlip)) return {};
  const double nu = drag.kinematic_visc;
  double a0 = 1.5 * nu * radius_m;
  if (drag.law == DragLaw::oseen) a0 *= 1.0 + 3.0 * radius_m * speed / (8.0 * nu);
  return {slip_m_s / speed, speed / (2.0 * nu), a0};
}

// E = exp(-a) and 1 - E for a = k r (1 - cos_t) >= 0 (dimensionless; E of docs/model.md 5, above),
// each to a few ulp, from one exponential: below ln 2 from expm1 (E = 1 + expm1(-a) keeps its
// accuracy there, E > 1/2), above it as 1 - E, which has no cancellation there.
// (The close pairs and pair cases evaluate this pair by pair: glibc's exp and expm1 together took
// 10 % of a 333-particle volume run.)
inline void exp_and_one_minus(double a, double& e, double& one_minus_e) {
  if (a < 0.6931471805599453) {
    const double em = expm1_nonpositive(-a);
    e = 1.0 + em;
    one_minus_e = -em;
  } else {
    e = std::exp(-a);
    one_minus_e = 1.0 - e;
  }
}

// Wake velocity [m/s] at separation r = x_i - x_j [m] (docs/model.md 5, the formulas above;
// reference scalar form, 1 - E from expm1 where E is near 1).
inline Vec3 wake_velocity(const Vec3& r, const WakeSource& s, double sigma) {
  const double rr = norm(r);
  if (s.a0 == 0.0 || rr == 0.0) return {};
  const Vec3 e_r = r / rr;
  const double c = dot(e_r, s.e_u);
  const double kr = s.k * rr;
  const double a = kr * (1.0 - c);
  double e, one_minus_e;
  exp_and_one_minus(a, e, one_minus_e);
  const double w_r = s.a0 / (rr * rr) * (one_minus_e - e * kr * (1.0 + c));
  const double w_t = sigma * s.a0 * s.k * e / rr;
  return (w_r + w_t * c) * e_r - w_t * s.e_u;
}

struct WakeParams {
  TangentialConvention tangential = TangentialConvention::paper;
  double cutoff_m = 0.0;  // r_c [m]; 0 means no cutoff
};

class Wake final : public Effect {
 public:
  explicit Wake(const WakeParams& p) : params_(p) {}
  std::string_view name() const override { return "wake"; }
  void accumulate(const EffectContext& ctx, EffectSums& sums) const override;
  const WakeParams& params() const { return params_; }

 private:
  WakeParams params_;
  // Per-source scratch (structure of arrays), rebuilt at every evaluation.
  mutable std::vector<double> eux_, euy_, euz_, k_, a0_;
  mutable AlignedVector<double> records_;  // AVX-512 kernel: one 64-byte record per source
};

}  // namespace sonodem
