// Wake pair evaluations per second: the reference scalar form, and the gather kernel over
// contiguous neighbours as the simulation runs it.
#include <benchmark/benchmark.h>

#include <random>

#include "core/simulation.hpp"
#include "physics/wake.hpp"

using namespace sonodem;

static void BM_WakePairReference(benchmark::State& state) {
  const Drag drag = Drag::make(DragLaw::oseen, Gas{});
  const WakeSource s = make_wake_source({0.3, 0.02, -0.004}, 4e-6, drag);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-300e-6, 300e-6);
  std::vector<Vec3> r(1024);
  for (auto& v : r) v = {u(rng), u(rng), u(rng)};
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(wake_velocity(r[k++ & 1023], s, -1.0));
  }
  state.counters["pairs/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WakePairReference);

// N particles, every other particle a partner (all pairs, open box): the bare gather kernel.
static void BM_WakeKernelAllPairs(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1e-3), v(-0.05, 0.05);
  Particles p;
  for (std::size_t i = 0; i < n; ++i) p.push_back({u(rng), u(rng), u(rng)}, {v(rng), v(rng), v(rng)}, 0.8e-6, 2236.66, i);
  PhysicsSet ps;
  ps.field = AcousticField(AcousticParams{1400.0, 1.218, WaveKind::travelling, 0.0}, ps.gas);
  ps.drag = Drag::make(DragLaw::oseen, ps.gas);
  ps.effects.push_back(std::make_unique<Wake>(WakeParams{TangentialConvention::paper, 0.0}));
  Simulation sim(std::move(p), Box::open(), std::move(ps), IntegratorKind::exponential, 1e-6);
  for (auto _ : state) sim.evaluate(0.0);
  state.counters["pairs/s"] = benchmark::Counter(static_cast<double>(sim.counters().pair_evaluations),
                                                 benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WakeKernelAllPairs)->Arg(256)->Arg(1024)->Unit(benchmark::kMicrosecond);
