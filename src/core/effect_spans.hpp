#pragma once
// Per-particle step lengths of the period-averaged integrator's slow forcing (docs/averaged.md 3,
// "Per-particle effect spans"): multirate stepping of the pair effects. A particle whose effects
// change slowly is evaluated only every M periods (its span); in between it integrates with its
// effects (the wake and the pair forces at the Q phase points) extrapolated linearly in time from
// its last two evaluations, while its partners move on. The global step stays as short as the
// closest pair needs, but the pair evaluations, the cost of a step, are made only for the
// particles whose span ends.
//
// The span is set as an ODE step size is: at each evaluation the extrapolation's miss is measured
// in the drift the effects drive, v_eff = period mean of w + F / (6 pi eta R) [m/s], and the next
// span is M_new = M sqrt(allowed / miss), allowed = relative |v_eff| + absolute (the miss of a
// linear extrapolation grows as M^2), at most twice M and at most max_periods. A particle is evaluated at the next step when it is new or
// merged, when its row reads a particle that is (its effects jumped), when its close pairs
// (close_pairs.hpp) are not those of its last evaluation, or when a contact candidate's surface
// gap is within its swing and the two are not a close pair (averaged_contacts.cpp). A close-pair
// member keeps only its other pairs' part: its close pairs are evaluated every step.
#include <cstdint>
#include <functional>
#include <istream>
#include <ostream>
#include <vector>

#include "core/close_pairs.hpp"
#include "core/neighbours.hpp"
#include "core/particles.hpp"
#include "core/path_history.hpp"

namespace sonodem {

struct SpanParams {
  int max_periods = 1;         // longest span [periods]; 1: every particle evaluated every step
  // The miss of the extrapolated drift at the end of a span may reach relative |v_eff| + absolute.
  double relative_tolerance = 0.03;
  double absolute_tolerance_m_s = 1e-6;  // [m/s]
  bool coast = true;  // inactive particles that are not in close pairs coast (see coasts())
};

class EffectSpans {
 public:
  EffectSpans(const SpanParams& params, std::size_t phase_points)
      : params_(params), effects_(phase_points * 6), path_(phase_points * 3),
        width_(2 * effects_ + kExtra + kMotion + path_) {}
  bool enabled() const { return params_.max_periods > 1; }

  // At the start of a step of `periods` periods, after the neighbour update: takes the kept spans
  // back in p's order and marks the particles to evaluate (see above); `rows` is the step's list.
  // The effects of the others are extrapolated to the step's middle period.
  void begin_step(const Particles& p, const NeighbourList& rows, const ClosePairs& close, int periods);
  bool active(std::size_t i) const { return active_[i] != 0; }
  // How many particles this step evaluates.
  std::size_t active_count() const { return active_count_; }
  // What an evaluation of this step reads: a list and the flags of its rows to evaluate
  // (EffectContext::rows; null: every row). Every particle active: `rows` itself. Fewer than
  // kCopyBelow of them (most steps once the spans have settled): a copy of their rows, small and
  // contiguous, as the row kernels read best (in place, scattered rows cost the wake kernel 5 %).
  // Otherwise `rows` in place with a flag per row: a copy would hold up to the whole list again
  // (0.36 KiB per particle at 10^5 particles, a = 432, early in a run).
  static constexpr double kCopyBelow = 0.25;
  const NeighbourList& active_list() const { return copied_ ? active_rows_ : *rows_; }
  const std::vector<char>* active_flags() const { return all_active_ || copied_ ? nullptr : &active_; }
  // The effects an inactive particle integrates with at this step: per phase point w (3) [m/s],
  // F (3) [N] (less the body forces), into out (6 Q floats).
  void effects_now(std::size_t i, float* out) const;
  // The same at phase point q only (6 floats).
  void effects_now(std::size_t i, std::size_t q, float* out) const;
  // After the last evaluation of a step: each active particle i of `which` stores the effects
  // that effects_of(i) points to (6 floats per phase point) and gets its span.
  void store(const Particles& p, const std::vector<std::uint32_t>& which, double viscosity_pa_s,
             const std::function<const float*(std::size_t)>& effects_of);
  // In the contact search, after a step of `periods` periods: the spans count down; then a close
  // candidate i gets at most `periods` more (cap), and keep() holds them for the next step.
  void count_down(int periods);
  void cap(std::size_t i, double periods);
  void keep(const Particles& p) { kept_.keep(p, block_, width_); }

  // Coasting (steps of one period): an inactive particle that is not a close-pair member need not
  // be integrated at all. Its deviation's displacement over the period, its chord, is extrapolated
  // linearly from those of its last two integrations (it coasts only when both are known), and its
  // path off the chord (what the contact search adds) and the history path are those of its last
  // integration.
  bool coasts(std::size_t i, bool member) const {
    return params_.coast && !active_[i] && !member && lead_ == 0.0 && motion(i)[kKnown] > 1.0f;
  }
  // Its chord at this period [m] (3), its path off the chord (3 Q floats [m]) and the largest
  // |offset| of that path [m].
  void coast(std::size_t i, double chord[3], float* path, double& path_max) const;
  // After an integration over one period of period_s [s]: particle i's chord [m], its path off the
  // chord (3 Q floats [m]) and its largest |offset| [m]. After coasting, the miss of its
  // extrapolated chord bounds its span as the effects' miss does (relative to |chord|, plus the
  // absolute tolerance times the period).
  void record_motion(std::size_t i, const double chord[3], const float* path, double path_max, double period_s);
  void forget_motion(std::size_t i);  // after a step of several periods

  // The blocks of this step, block_floats() floats per particle in p's order (shared among
  // processes before keep(): AveragedIntegrator::share_spans).
  float* blocks() { return block_.data(); }
  std::size_t block_floats() const { return width_; }

  void save(std::ostream& out) const { kept_.save(out); }
  void load(std::istream& in) { kept_.load(in); }

 private:
  // A block: the effects of the last evaluation (6 Q), their slope per period (6 Q), then periods
  // left, age (periods since the evaluation's step began), whether the slope is known, the
  // evaluation's time within its step (its middle period) and two 24-bit hashes of the close
  // partners' ids (0 for none; exact in floats).
  static constexpr std::size_t kExtra = 6;
  // Periods from the last evaluation to the middle of this step, from a block's extras.
  double elapsed(const float* extra) const { return extra[1] + lead_ - extra[3]; }
  float* block(std::size_t i) { return &block_[i * width_]; }
  // After the extras: the chord of the last integrated period (3) [m], its slope per period (3),
  // the path's largest |offset| [m], periods since that integration, what is known (0: nothing,
  // 1: the chord, 2: its slope as well); then the path off the chord (3 Q).
  static constexpr std::size_t kMotion = 9, kChord = 0, kChordSlope = 3, kPathMax = 6, kMotionAge = 7, kKnown = 8;
  const float* motion(std::size_t i) const { return &block_[i * width_ + 2 * effects_ + kExtra]; }
  float* motion(std::size_t i) { return &block_[i * width_ + 2 * effects_ + kExtra]; }
  SpanParams params_;
  std::size_t effects_, path_, width_;
  PathHistory kept_;                 // between steps, matched by id and radius
  std::vector<float> block_;         // during a step, in particle order
  std::vector<char> matched_, active_;
  std::vector<float> close_hash_;    // this step's two hashes per particle
  double lead_ = 0.0;
  NeighbourList active_rows_;            // when copied_
  const NeighbourList* rows_ = nullptr;  // this step's list
  bool copied_ = false;
  bool all_active_ = true;
  std::size_t active_count_ = 0;
};

}  // namespace sonodem
