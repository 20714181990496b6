// One row of the scaling table: a fly-ash volume of N particles at N0 with cutoff a R_pm, stepped
// for a fixed number of steps after its first neighbour build; prints a CSV row with
// particle-steps per second, wake pair evaluations per second and the phase times; on stderr the
// peak resident set and the neighbour list's size (bench/memory.sh reads them).
// Usage: volume_scaling CASE.toml N [WARMUP+]STEPS [key=value ...]
// WARMUP steps run untimed after the first build: the cost of a later window of the run, so that
// two sizes compare at the same stage of their arrangement (the first periods cost less).
#include <fmt/format.h>
#include <omp.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

#include "cases/volume.hpp"
#include "core/averaged_integrator.hpp"
#include "core/verlet_list.hpp"
#include "io/config.hpp"

using namespace sonodem;

int main(int argc, char** argv) {
  if (argc < 4) {
    fmt::print(stderr, "usage: volume_scaling CASE.toml N [WARMUP+]STEPS [key=value ...]\n");
    return 2;
  }
  std::vector<std::string> sets{std::string("volume.count=") + argv[2], "run.t_end=1"};
  for (int k = 4; k < argc; ++k) sets.emplace_back(argv[k]);
  try {
    const CaseDef def = load_case(argv[1], sets);
    const auto t_setup = std::chrono::steady_clock::now();
    Simulation sim = make_volume_simulation(def);
    sim.step();  // first build
    const double setup = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_setup).count();
    const std::string steps_arg = argv[3];
    const auto plus = steps_arg.find('+');
    const long warmup = plus == std::string::npos ? 0 : std::atol(steps_arg.substr(0, plus).c_str());
    const long steps = std::atol(plus == std::string::npos ? argv[3] : argv[3] + plus + 1);
    for (long k = 0; k < warmup; ++k) sim.step();
    const auto ticks0 = sim.counters().steps;  // resolved steps, or periods of the averaged scheme
    const auto evals0 = sim.counters().pair_evaluations;
    const auto builds0 = sim.counters().neighbour_builds;
    const PhaseTimes before = sim.phase_times();
    double particle_steps = 0.0;
    const auto t0 = std::chrono::steady_clock::now();
    for (long k = 0; k < steps; ++k) {
      sim.step();
      particle_steps += static_cast<double>(sim.particles().size());
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double pairs = static_cast<double>(sim.counters().pair_evaluations - evals0);
    const auto& t = sim.phase_times().seconds;
    fmt::print("{},{},{},{:.4g},{:.4g},{:.4g},{:.4g},{:.1f},{},{:.3f},{:.3f},{:.3f},{:.2f}\n", def.volume.count,
               omp_get_max_threads(), steps, wall, particle_steps / wall, 1e9 * wall / particle_steps, pairs / wall,
               pairs / particle_steps, sim.counters().neighbour_builds - builds0,
               t[PhaseTimes::forces] - before.seconds[PhaseTimes::forces],
               t[PhaseTimes::neighbours] - before.seconds[PhaseTimes::neighbours],
               t[PhaseTimes::contacts] - before.seconds[PhaseTimes::contacts], setup);
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    const auto n = static_cast<double>(std::max<std::size_t>(1, sim.particles().size()));
    fmt::print(stderr, "ticks_per_step={:.3f} ", static_cast<double>(sim.counters().steps - ticks0) / static_cast<double>(std::max(1L, steps)));
    fmt::print(stderr, "peak_rss_kib={} list_entries_per_particle={:.1f} list_capacity_bytes_per_particle={:.1f}\n",
               usage.ru_maxrss, static_cast<double>(sim.neighbour_list().entries()) / n,
               static_cast<double>(sim.neighbour_list().bytes()) / n);
    if (auto* avg = dynamic_cast<AveragedIntegrator*>(&sim.integrator()))
      fmt::print(stderr, "periodic_states={}\n", avg->states().size());
    if (auto* verlet = dynamic_cast<const VerletCellStrategy*>(&sim.neighbour_strategy()))
      fmt::print(stderr, "renewed_rows={}\n", verlet->renewals());
  } catch (const std::exception& e) {
    fmt::print(stderr, "volume_scaling: {}\n", e.what());
    return 2;
  }
  return 0;
}
