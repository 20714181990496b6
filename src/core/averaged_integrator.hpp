#pragma once
// The period-averaged integrator (integrator.scheme = "averaged"; docs/averaged.md, built on
// docs/model.md 3-8). Steps are whole acoustic periods. Each particle's fast oscillation is the
// periodic state of a lone particle of its size (physics/periodic_state.hpp); only the slow
// deviation dv = v_int - v_lone is integrated:
//
//   m d(dv)/dt = C(|s|) s - C(|s0|) s0 + F,     s = s0 + w - dv
//
// with s0 the lone slip, w the wake and F the pair forces (every Effect less the body forces,
// which the lone state holds). The effects are evaluated at Q phase points of the period, at the
// oscillating positions and slips of the middle period of the step, and dv is integrated exactly
// over each of the Q sub-steps with the rates frozen there; a predictor-corrector iteration
// (`corrections` passes) re-evaluates the effects on the path and deviation the last pass gave: the period average of the drag
// response, the correlation of the Oseen drag coefficient with the oscillating wake and the drift
// inertia all follow from that integration. Contacts: the closest approach of the relative path
// (mean drift plus relative oscillation) sampled along the step. With per-particle effect spans
// (effect_spans.hpp) only the rows of the particles whose span ends are evaluated; the others
// integrate with their extrapolated effects.
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/close_pairs.hpp"
#include "core/effect_spans.hpp"
#include "core/integrator.hpp"
#include "core/path_history.hpp"
#include "core/physics_set.hpp"
#include "physics/periodic_state.hpp"

namespace sonodem {

// What the first evaluation of a step is made on (docs/averaged.md 2): the straight drift at the
// deviation of the step start, or the path of the previous step's last period (its converged
// deviation within the period), which the corrector passes then refine.
enum class Predictor { straight, history };

struct AveragedParams {
  int phase_points = 16;         // Q: effect evaluations per pass
  int corrections = 3;           // corrector passes: effects re-evaluated on the predicted path
  Predictor predictor = Predictor::straight;
  int max_periods = 64;          // periods per step at most
  double gap_fraction = 0.05;    // relative drift per step <= this fraction of the smallest surface gap
  double max_step_drift_m = 0.0; // any particle's drift per step at most [m] (Verlet skin); 0 = none
  int contact_samples = 256;     // relative positions per period in the contact search
  // Width in ln R of the size classes that share one lone periodic state (0: one per radius):
  // a particle oscillates and settles as the class centre, within half the width of its radius.
  double state_class_width = 0.0;
  // Pairs whose relative oscillation passes them close by, evaluated at K Q points (close_pairs.hpp).
  ClosePairParams close_pairs;
  // Per-particle spans of the effects (effect_spans.hpp); max_periods 1: off.
  SpanParams spans;
  // Near-pair correction (docs/averaged.md 2): the corrector passes evaluate again only the pairs
  // within this distance at the step start [m]; the part of the farther pairs is that of the
  // step's first evaluation. 0: every pair in every pass.
  double corrector_reach_m = 0.0;
};

class AveragedIntegrator final : public Integrator {
 public:
  AveragedIntegrator(const AveragedParams& params, const PhysicsSet& physics);
  std::string_view name() const override { return "averaged"; }
  std::int64_t advance(Simulation& sim, std::int64_t max_ticks) override;
  std::vector<ContactPair> contacts(const Simulation& sim, double* first_contact_s) override;
  void save(std::ostream& out, const Simulation& sim) const override;
  void load(std::istream& in, Simulation& sim) override;
  // The last step's close-pair members and, with spans, the particles it evaluated (of this
  // process's view: under MPI, its own rows' part).
  std::string end_summary() const override;

  const AveragedParams& params() const { return params_; }
  std::int64_t steps() const { return steps_; }
  std::int64_t next_periods() const { return next_periods_; }
  PeriodicStates& states() { return states_; }
  const ClosePairs& close_pairs() const { return close_; }  // those of the last step

 private:
  void look_up_states(const Particles& p, double period_s);
  // A state's lone velocity and displacement (x, z) at the Q phase points, then its velocity at
  // the period start: 4 Q + 2 values, computed once per state (the Fourier series evaluated per
  // particle and phase point took about 45 % of an averaged step).
  const double* phase_table(const PeriodicState& s, double period_s);
  // The same at the stored sub-points (fine_slot; velocity and displacement, 4 values each) for
  // close pairs.
  const double* fine_table(const PeriodicState& s, double period_s);
  // The lone displacement (x, z) [m] at the contact search's samples k = 1 .. contact_samples of a
  // period, 2 (samples + 1) values, the same numbers the search would sum from the series; for at
  // most kSampleTables states (4 KiB each at 256 samples; the first ones met, kept for the run),
  // null for the others, which the search sums as before (averaged_contacts.cpp).
  const double* sample_table(const PeriodicState& s, double period_s);
  static constexpr std::size_t kSampleTables = 1024;
  void select_close_pairs(Simulation& sim);
  // The close pairs at phase point q and at its K sub-points; fills fine_ from the full sums at q.
  void evaluate_close(Simulation& sim, std::size_t q, int periods, bool on_predicted_path, const EffectSums& at_q);
  // sources, rows: EffectContext::sources and rows (null: all particles, all rows).
  void evaluate_effects(Simulation& sim, const NeighbourList& list, const std::vector<std::uint32_t>* sources,
                        double t_field_s, double u_m_s, EffectSums& out, const std::vector<char>* rows = nullptr);
  // pass: 0 for the step's first evaluation, then 1, 2, ... for the corrector passes.
  void evaluate_phases(Simulation& sim, int periods, bool on_predicted_path, int pass);
  bool corrects_near_only() const { return params_.corrector_reach_m > 0.0 && params_.corrections > 0; }
  // The near-pair correction (averaged_near.cpp): this step's near_rows_ and far_slot_; at phase
  // point q of the first evaluation the far part (its sums less those of near_rows_) is held, and
  // in the corrector passes added back.
  void find_near_pairs(const Simulation& sim);
  void hold_far(std::size_t q, const EffectSums& full, const EffectSums& near);
  void add_far(std::size_t q, EffectSums& sums) const;
  // all: every own particle; else those whose path a new pass changes (repredicted_).
  void integrate(Simulation& sim, int periods, bool commit, bool all);
  // Fills per_phase_ with this step's first path from the kept history (particles matched by id and radius;
  // the others, merged or new, on the straight drift). False when there is no history yet.
  bool predict_from_history(const Particles& p, int periods, double period_s);
  bool keeps_history() const { return params_.predictor == Predictor::history; }

  AveragedParams params_;
  PeriodicStates states_;
  // Saved in checkpoints: the length of the next step and the step count.
  std::int64_t next_periods_ = 1;
  std::int64_t steps_ = 0;
  // Scratch of one step.
  int periods_ = 0;
  std::vector<const PeriodicState*> state_of_;
  std::vector<const double*> table_of_;
  // Per particle, kept beside its state (they depend on the radius and density alone): the state's
  // mean drift (x, z) [m/s] and the body forces m a_body [N] (docs/model.md 3), read at every
  // phase point.
  std::vector<double> mean_drift_, body_force_;
  std::vector<double> looked_up_;  // radius [m] and density [kg/m^3] per particle that state_of_ is for
  std::unordered_map<const PeriodicState*, std::vector<double>> tables_, sample_tables_;
  std::vector<const double*> sample_table_of_;
  std::vector<double> dvx_, dvy_, dvz_;  // deviation at the start of the step [m/s]
  // Per (particle, phase point), 6 values in single precision (6e-8 relative, far below the error
  // of Q phase points): after an evaluation the effects (kPerPhase values), after an integration
  // the path the next evaluation is made on, the displacement since the step start less the lone
  // mean drift [m] (3) and the deviation dv [m/s] (3), at the middle period's phase points. Each
  // slot is read before it is overwritten, so one array holds both (issue 8, memory).
  std::vector<float> per_phase_;
  // Predictor::history: the path of the last period of the previous step, per (particle, phase
  // point): displacement since that period's start less the lone mean drift [m] (3), dv [m/s] (3).
  // It lives in per_phase_ during a step, so it costs no memory of its own. Saved in checkpoints.
  PathHistory history_;
  std::vector<char> matched_;
  EffectSpans spans_;
  std::vector<std::uint32_t> repredicted_;  // own particles evaluated at this step, and close-pair members
  std::vector<std::uint32_t> integrated_;   // own particles that do not coast (effect_spans.hpp)
  std::vector<double> chord_;               // per particle: its deviation's displacement over the last period [m]
  void coast_and_record(Simulation& sim, int periods);
  void share_spans(const Simulation& sim);  // averaged_share.cpp
  // At the step start: which particles are evaluated, predicted again, integrated (averaged_spans.cpp).
  void begin_spans(Simulation& sim, int periods);
  bool evaluated(std::size_t i) const { return !spans_.enabled() || spans_.active(i); }
  // This step's deviation path within its last period, per (particle, sub-step end): position
  // less the straight chord of the period [m] (3 values); the contact search adds it.
  std::vector<float> path_;              // single precision, as per_phase_
  std::vector<double> path_max_;         // largest |offset| per particle [m]
  Vec3 path_offset(std::size_t i, double period_fraction) const;
  // The points of i's deviation path in a period (Q, or K Q for a close-pair member).
  std::size_t path_points(std::size_t i) const;
  // Close pairs (docs/averaged.md 2): the pairs, each member's first-harmonic amplitudes (4 per
  // particle [m]), its deviation held at the phase point (6), and per (member, stored sub-point)
  // the effects (kPerPhase values) with the close pairs evaluated at the sub-point.
  ClosePairs close_;
  std::vector<double> amplitude_, held_;
  std::vector<const double*> fine_table_of_;
  std::unordered_map<const PeriodicState*, std::vector<double>> fine_tables_;
  std::vector<float> fine_;
  // fine_ holds, as per_phase_, the effects or the last pass's path (fine_holds_path_: a pass of
  // this step wrote it), and after the last pass the member's deviation path off the chord of
  // its last period at the K Q sub-step ends (as path_, 3 values each), which fits in its
  // fine_stride() values.
  // Per (member, phase point): its sums at the phase point less its close pairs' (6).
  std::vector<double> close_base_;
  // The sums of an evaluation at the phase points and of the close pairs alone (scratch, kept:
  // allocated anew per phase point they cost a page fault per 4 KiB, 4-6 % of a step).
  EffectSums phase_sums_, close_sums_;
  // What a particle keeps of this step's evaluation (effect_spans.hpp): 6 floats per phase point,
  // as per_phase_ (F less the body forces); for a close-pair member its other pairs' part alone.
  void keep_effects(const Simulation& sim);
  bool fine_holds_path_ = false;
  int fine_points() const { return close_.any() ? params_.close_pairs.points : 1; }
  // For an odd K the middle sub-point of each phase interval is the phase point itself: its
  // values are those of per_phase_ and the phase table, and are not stored again.
  std::size_t shared_sub_point() const { return fine_points() % 2 == 1 ? fine_points() / 2 : fine_points(); }
  std::size_t stored_sub_points() const { return fine_points() - (fine_points() % 2 == 1 ? 1 : 0); }
  std::size_t fine_stride() const {  // values of fine_ per member
    return static_cast<std::size_t>(params_.phase_points) * stored_sub_points() * 6;
  }
  // Sub-point k of phase interval q in the per-member stores; -1 for the shared middle point.
  std::int64_t fine_slot(std::size_t q, std::size_t k) const {
    const std::size_t shared = shared_sub_point();
    if (k == shared) return -1;
    return static_cast<std::int64_t>(q * stored_sub_points() + (k < shared ? k : k - 1));
  }
  // Several processes (src/parallel): each evaluates the effects on its own particles and
  // integrates them; their paths and end states are then shared (share_owned), so that every
  // process continues from the same state. Set at each step.
  std::vector<std::uint32_t> owned_;     // this process's particles, in index order
  const int* owner_ = nullptr;           // owner of each particle; null: all are this process's
  int rank_ = 0;
  std::vector<int> member_owner_;        // owner of each close-pair member
  std::vector<char> member_read_;        // whether this process's close rows read each member
  const std::vector<std::uint32_t>* list_sources_ = nullptr;  // what the own rows read (null: all)
  std::vector<std::uint32_t> close_sources_;                  // what the close pairs read
  std::uint64_t own_evaluations_ = 0;    // pair evaluations of this step on this process
  bool mine(std::size_t i) const { return !owner_ || owner_[i] == rank_; }
  void find_owned(Simulation& sim);
  // After an integration pass: the owners' paths (and, when `commit`, end states) on every process.
  void share_owned(Simulation& sim, bool commit, bool paths);
  NeighbourList near_rows_;              // the rows' pairs within corrector_reach_m at the step start
  std::vector<std::uint32_t> near_sources_;  // what near_rows_ reads
  std::vector<std::uint32_t> near_placed_;   // that and close_sources_: what a corrector pass places
  EffectSums near_sums_;
  std::vector<std::uint32_t> far_slot_;  // per particle: its block in far_ (UINT32_MAX: none)
  std::vector<float> far_;               // per (far_slot_, phase point): the far part, w [m/s] (3) and F [N] (3)
  Particles phase_;                      // the particles at one phase point
  std::vector<double> slip_x_, slip_y_, slip_z_;
};

}  // namespace sonodem
