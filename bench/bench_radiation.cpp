// The cost of a mutual radiation pressure pair evaluation against a wake pair evaluation, side by
// side in one run: each effect alone, evaluated on the same 145 dB, 333-particle volume
// (a = 720, the case's own neighbour list and cutoff), counted per pair within r_c.
#include <benchmark/benchmark.h>

#include "cases/volume.hpp"
#include "io/config.hpp"

using namespace sonodem;

namespace {
void evaluate_alone(benchmark::State& state, std::vector<std::string> sets) {
  sets.insert(sets.end(), {"run.t_end=1.0", "body.gravity=false", "body.buoyancy=false"});
  const CaseDef def = load_case(SONODEM_SOURCE_DIR "/examples/flyash/145dB_333_a720.toml", sets);
  Simulation sim = make_volume_simulation(def);
  for (int k = 0; k < 20; ++k) sim.step();
  const auto evals0 = sim.counters().pair_evaluations;
  double t = sim.time();
  for (auto _ : state) sim.evaluate(t += 1e-7);
  const double pairs = static_cast<double>(sim.counters().pair_evaluations - evals0);
  state.counters["pairs/s"] = benchmark::Counter(pairs, benchmark::Counter::kIsRate);
  state.counters["ns/pair"] = benchmark::Counter(pairs / 1e9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
}  // namespace

static void BM_VolumeEffect_Wake(benchmark::State& s) { evaluate_alone(s, {"wake.tangential=oseen"}); }
BENCHMARK(BM_VolumeEffect_Wake)->Unit(benchmark::kMicrosecond);
static void BM_VolumeEffect_StreamingWake(benchmark::State& s) { evaluate_alone(s, {"wake.model=streaming"}); }
BENCHMARK(BM_VolumeEffect_StreamingWake)->Unit(benchmark::kMicrosecond);
static void BM_VolumeEffect_StreamingWakeMeanOnly(benchmark::State& s) {
  evaluate_alone(s, {"wake.model=streaming", "wake.first_order=false"});
}
BENCHMARK(BM_VolumeEffect_StreamingWakeMeanOnly)->Unit(benchmark::kMicrosecond);
static void BM_VolumeEffect_RadiationViscous(benchmark::State& s) {
  evaluate_alone(s, {"wake.enabled=false", "radiation_pressure.enabled=true"});
}
BENCHMARK(BM_VolumeEffect_RadiationViscous)->Unit(benchmark::kMicrosecond);
static void BM_VolumeEffect_RadiationInviscid(benchmark::State& s) {
  evaluate_alone(s, {"wake.enabled=false", "radiation_pressure.enabled=true",
                     "radiation_pressure.model=inviscid"});
}
BENCHMARK(BM_VolumeEffect_RadiationInviscid)->Unit(benchmark::kMicrosecond);
