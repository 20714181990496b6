// Full steps of the paper's fly-ash volumes: particle-steps per second and wake pair evaluations
// (pairs within r_c) per second, neighbour-list builds and contacts included.
#include <benchmark/benchmark.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "cases/volume.hpp"
#include "io/config.hpp"

using namespace sonodem;

namespace {
void run_steps(benchmark::State& state, const std::string& file, std::vector<std::string> sets) {
  sets.push_back("run.t_end=1.0");
  const CaseDef def = load_case(SONODEM_SOURCE_DIR "/examples/flyash/" + file, sets);
  Simulation sim = make_volume_simulation(def);
  for (int k = 0; k < 50; ++k) sim.step();  // first list build out of the timing
  const auto evals0 = sim.counters().pair_evaluations;
  const auto steps0 = sim.counters().steps;
  double particle_steps = 0.0;
  for (auto _ : state) {
    sim.step();
    particle_steps += static_cast<double>(sim.particles().size());
  }
  const int threads = omp_get_max_threads();
  state.counters["threads"] = threads;
  state.counters["particle-steps/s"] = benchmark::Counter(particle_steps, benchmark::Counter::kIsRate);
  state.counters["pairs/s"] = benchmark::Counter(static_cast<double>(sim.counters().pair_evaluations - evals0),
                                                 benchmark::Counter::kIsRate);
  state.counters["pairs/s/core"] = benchmark::Counter(
      static_cast<double>(sim.counters().pair_evaluations - evals0) / threads, benchmark::Counter::kIsRate);
  state.counters["builds/1000 steps"] =
      1000.0 * static_cast<double>(sim.counters().neighbour_builds) / static_cast<double>(sim.counters().steps - steps0 + 50);
}
}  // namespace

static void BM_Volume145dB333(benchmark::State& s) { run_steps(s, "145dB_333_a720.toml", {"wake.tangential=oseen"}); }
BENCHMARK(BM_Volume145dB333)->Unit(benchmark::kMillisecond)->MinTime(3.0);
static void BM_Volume142dB2664(benchmark::State& s) { run_steps(s, "142dB_2664_a432.toml", {"wake.tangential=oseen"}); }
BENCHMARK(BM_Volume142dB2664)->Unit(benchmark::kMillisecond)->MinTime(3.0);

namespace {
// One acoustic period per iteration, resolved (250 steps) or period-averaged (one step of one or
// more periods) side by side (issue 8): periods and particle-periods per second, and pair
// evaluations per period, the figure the averaged scheme is meant to cut.
// warm_up: periods before the timing (the list's first build; the spans' growth from one period).
void run_periods(benchmark::State& state, const std::string& file, std::vector<std::string> sets, int warm_up = 2) {
  sets.push_back("run.t_end=1.0");
  const CaseDef def = load_case(SONODEM_SOURCE_DIR "/examples/flyash/" + file, sets);
  Simulation sim = make_volume_simulation(def);
  const auto ticks_per_period = std::max<std::int64_t>(1, std::llround(1.0 / (def.acoustic.frequency * sim.dt())));
  while (sim.counters().steps < warm_up * ticks_per_period) sim.step();
  const auto evals0 = sim.counters().pair_evaluations;
  const auto ticks0 = sim.counters().steps;
  double particle_periods = 0.0;
  for (auto _ : state) {
    const auto target = sim.counters().steps + ticks_per_period;
    while (sim.counters().steps < target) sim.step();
    particle_periods += static_cast<double>(sim.particles().size());
  }
  const double periods = static_cast<double>(sim.counters().steps - ticks0) / static_cast<double>(ticks_per_period);
  state.counters["threads"] = omp_get_max_threads();
  state.counters["periods/s"] = benchmark::Counter(periods, benchmark::Counter::kIsRate);
  state.counters["particle-periods/s"] = benchmark::Counter(particle_periods, benchmark::Counter::kIsRate);
  state.counters["pairs/period"] = static_cast<double>(sim.counters().pair_evaluations - evals0) / periods;
}
}  // namespace

static void BM_Period142dB2664_Resolved(benchmark::State& s) {
  run_periods(s, "142dB_2664_a432.toml", {"wake.tangential=oseen"});
}
BENCHMARK(BM_Period142dB2664_Resolved)->Unit(benchmark::kMillisecond)->MinTime(3.0);
static void BM_Period142dB2664_Averaged(benchmark::State& s) {
  run_periods(s, "142dB_2664_a432.toml", {"wake.tangential=oseen", "integrator.scheme=averaged"});
}
BENCHMARK(BM_Period142dB2664_Averaged)->Unit(benchmark::kMillisecond)->MinTime(3.0);
// The default without its close-pair sub-points (docs/averaged.md 2): what they cost.
static void BM_Period142dB2664_AveragedWithoutClosePairs(benchmark::State& s) {
  run_periods(s, "142dB_2664_a432.toml", {"wake.tangential=oseen", "integrator.scheme=averaged", "integrator.close_pair_points=1"});
}
BENCHMARK(BM_Period142dB2664_AveragedWithoutClosePairs)->Unit(benchmark::kMillisecond)->MinTime(3.0);
static void BM_Period142dB2664_AveragedPredictorOnly(benchmark::State& s) {
  run_periods(s, "142dB_2664_a432.toml", {"wake.tangential=oseen", "integrator.scheme=averaged", "integrator.corrections=0"});
}
BENCHMARK(BM_Period142dB2664_AveragedPredictorOnly)->Unit(benchmark::kMillisecond)->MinTime(3.0);
static void BM_Period142dB2664_AveragedHistoryOneCorrection(benchmark::State& s) {
  run_periods(s, "142dB_2664_a432.toml",
              {"wake.tangential=oseen", "integrator.scheme=averaged", "integrator.predictor=history", "integrator.corrections=1"});
}
BENCHMARK(BM_Period142dB2664_AveragedHistoryOneCorrection)->Unit(benchmark::kMillisecond)->MinTime(3.0);
namespace {
// The 142 dB volume, oseen convention, averaged with the history predictor and `corrections`
// passes, plus `more`, timed after 30 periods (the spans have grown by then).
void run_history(benchmark::State& state, int corrections, std::vector<std::string> more = {}) {
  std::vector<std::string> sets = {"wake.tangential=oseen", "integrator.scheme=averaged", "integrator.predictor=history",
                                   "integrator.corrections=" + std::to_string(corrections)};
  sets.insert(sets.end(), more.begin(), more.end());
  run_periods(state, "142dB_2664_a432.toml", sets, 30);
}
}  // namespace

// The setting of the volume studies (history, 2 corrections), without and with per-particle effect
// spans (docs/averaged.md 3).
static void BM_Period142dB2664_AveragedHistoryTwoCorrections(benchmark::State& s) { run_history(s, 2); }
BENCHMARK(BM_Period142dB2664_AveragedHistoryTwoCorrections)->Unit(benchmark::kMillisecond)->MinTime(3.0);
static void BM_Period142dB2664_AveragedHistoryTwoCorrectionsSpans(benchmark::State& s) {
  run_history(s, 2, {"integrator.span_max_periods=16", "integrator.span_tolerance=0.1"});
}
BENCHMARK(BM_Period142dB2664_AveragedHistoryTwoCorrectionsSpans)->Unit(benchmark::kMillisecond)->MinTime(3.0);
// The speed setting of docs/averaged.md 6 (Q = 16, one correction, spans (16, 0.3)) beside Q = 8
// with two corrections and the close pairs of Q = 16 (close_pair_sweep = 0.4, section 5).
static void BM_Period142dB2664_AveragedQ16OneCorrectionSpans(benchmark::State& s) {
  run_history(s, 1, {"integrator.span_max_periods=16", "integrator.span_tolerance=0.3"});
}
BENCHMARK(BM_Period142dB2664_AveragedQ16OneCorrectionSpans)->Unit(benchmark::kMillisecond)->MinTime(3.0);
static void BM_Period142dB2664_AveragedQ8TwoCorrectionsSpans(benchmark::State& s) {
  run_history(s, 2, {"integrator.span_max_periods=16", "integrator.span_tolerance=0.3", "integrator.phase_points=8",
                     "integrator.close_pair_sweep=0.4"});
}
BENCHMARK(BM_Period142dB2664_AveragedQ8TwoCorrectionsSpans)->Unit(benchmark::kMillisecond)->MinTime(3.0);
// The same with the near-pair correction (docs/averaged.md 2): the corrector passes evaluate again
// only the pairs within 0.3 r_c.
static void BM_Period142dB2664_AveragedQ8TwoCorrectionsSpansNear(benchmark::State& s) {
  run_history(s, 2, {"integrator.span_max_periods=16", "integrator.span_tolerance=0.3", "integrator.phase_points=8",
                     "integrator.close_pair_sweep=0.4", "integrator.corrector_reach=0.3"});
}
BENCHMARK(BM_Period142dB2664_AveragedQ8TwoCorrectionsSpansNear)->Unit(benchmark::kMillisecond)->MinTime(3.0);
