#pragma once
// The one interface behind which every additive physical effect sits (docs/model.md sections 3-6).
// An effect adds, for every particle i, either a gas-velocity perturbation at i (a "flow"
// effect: the acoustic wake) or a force on i (gravity, buoyancy, mutual radiation pressure).
// The simulation loop calls each registered effect once per force evaluation; the loops over
// particles and neighbours live inside the effect, so one virtual call serves all pairs.
#include <memory>
#include <string_view>
#include <vector>

#include "core/box.hpp"
#include "core/neighbours.hpp"
#include "core/particles.hpp"
#include "physics/acoustic_field.hpp"
#include "physics/drag.hpp"
#include "physics/gas.hpp"

namespace sonodem {

// What an effect may read during one force evaluation.
struct EffectContext {
  const Particles& particles;
  const NeighbourList& neighbours;
  const Box& box;
  const Gas& gas;
  const Drag& drag;
  const AcousticField& field;
  double t_field;  // time at which u_ac is evaluated [s]
  double u_ac;     // u_ac(t_field) along e_x [m/s]
  // Slip U_j of each particle relative to the unperturbed acoustic field [m/s] (docs/model.md 5).
  const std::vector<double>& slip_x;
  const std::vector<double>& slip_y;
  const std::vector<double>& slip_z;
  // The particles whose source terms the rows read (NeighbourList::sources), in increasing order;
  // null: all. The others' per-particle terms are neither computed nor read (the close pairs of
  // the averaged integrator, another process's particles).
  const std::vector<std::uint32_t>* sources = nullptr;
  // The rows to evaluate, rows[i] != 0 (null: every row): with effect spans only the particles
  // whose effects are renewed at this step (effect_spans.hpp). A row left out adds nothing, as an
  // empty row would; the list is read in place rather than copied without the others' rows.
  const std::vector<char>* rows = nullptr;
  // Whether row i has partners to evaluate.
  bool evaluates(std::size_t i) const {
    return (!rows || (*rows)[i] != 0) && neighbours.end(i) != neighbours.begin(i);
  }
};

// f(j) for every source particle j of ctx.
template <class Fn>
void for_each_source(const EffectContext& ctx, Fn&& f) {
  if (ctx.sources) {
    for (const std::uint32_t j : *ctx.sources) f(static_cast<std::size_t>(j));
  } else {
    for (std::size_t j = 0; j < ctx.particles.size(); ++j) f(j);
  }
}

// The same for an f that only writes the entries of j: shared among the threads once there are
// enough sources to pay for a parallel region (the values do not depend on the split).
template <class Fn>
void for_each_source_parallel(const EffectContext& ctx, Fn&& f) {
  constexpr std::size_t kMinParallel = 1024;
  const std::size_t count = ctx.sources ? ctx.sources->size() : ctx.particles.size();
  const std::uint32_t* list = ctx.sources ? ctx.sources->data() : nullptr;
#pragma omp parallel for schedule(static) if (count >= kMinParallel)
  for (std::size_t k = 0; k < count; ++k) f(list ? static_cast<std::size_t>(list[k]) : k);
}

// What effects add to, per particle (structure of arrays, zeroed before each evaluation).
struct EffectSums {
  std::vector<double> wx, wy, wz;  // gas-velocity perturbation at i [m/s]
  std::vector<double> fx, fy, fz;  // force on i [N]
  std::uint64_t pair_evaluations = 0;  // pairs within the cutoff that were evaluated
  void reset(std::size_t n);
};

class Effect {
 public:
  virtual ~Effect() = default;
  virtual std::string_view name() const = 0;
  virtual void accumulate(const EffectContext& ctx, EffectSums& sums) const = 0;
};

using EffectList = std::vector<std::unique_ptr<Effect>>;

}  // namespace sonodem
