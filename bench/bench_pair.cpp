// One pair case of Table 1 (row 1: 700 Hz, 142 um, on the axis; 2568 steps), whole run.
#include <benchmark/benchmark.h>

#include "cases/pair.hpp"
#include "io/config.hpp"

using namespace sonodem;

static void BM_PairCaseRow1(benchmark::State& state) {
  const CaseDef def = load_case(SONODEM_SOURCE_DIR "/examples/gonzalez2003/pairs.toml");
  std::int64_t steps = 0;
  for (auto _ : state) {
    const PairResult r = run_pair(def);
    steps += r.steps;
    benchmark::DoNotOptimize(r.t_agg_s);
  }
  state.counters["particle-steps/s"] = benchmark::Counter(2.0 * static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_PairCaseRow1)->Unit(benchmark::kMillisecond);
