// A short run of the paper's 145 dB fly-ash volume (333 particles, a = 720, paper convention):
// N/N0 falls, and total particle volume is conserved through every merge.
#include <gtest/gtest.h>

#include "cases/volume.hpp"
#include "io/config.hpp"

using namespace sonodem;

TEST(Flyash, NumberFallsAndVolumeIsConserved) {
  const CaseDef def = load_case(SONODEM_SOURCE_DIR "/examples/flyash/145dB_333_a720.toml", {"run.t_end=0.02"});
  Simulation sim = make_volume_simulation(def);
  auto total_volume = [&] {
    double v = 0.0;
    for (std::size_t i = 0; i < sim.particles().size(); ++i) v += sim.particles().volume(i);
    return v;
  };
  const double v0 = total_volume();
  sim.run_until(def.t_end());
  const double n_over_n0 = static_cast<double>(sim.particles().size()) / 333.0;
  std::printf("N/N0 after %.3f s: %.4f (%lld merges)\n", sim.time(), n_over_n0,
              static_cast<long long>(sim.counters().merges));
  EXPECT_LT(n_over_n0, 0.99);
  // Every merge event removes at least one particle.
  EXPECT_LE(sim.particles().size() + static_cast<std::size_t>(sim.counters().merges), 333u);
  EXPECT_NEAR(total_volume(), v0, 1e-13 * v0);
}
