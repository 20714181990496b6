// Full steps of the paper's fly-ash volumes: particle-steps per second and wake pair evaluations
// (pairs within r_c) per second, neighbour-list builds and contacts included.
#include <benchmark/benchmark.h>

#include <omp.h>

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
