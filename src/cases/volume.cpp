#include "cases/volume.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <unordered_map>

#include "cases/setup.hpp"
#include "core/verlet_list.hpp"

namespace sonodem {

VolumeGeometry volume_geometry(const CaseDef& def) {
  const auto& v = def.volume;
  VolumeGeometry g{};
  g.edge_m = std::cbrt(static_cast<double>(v.count) / v.concentration);
  g.cutoff_m = def.wake.cutoff_factor > 0.0 ? def.wake.cutoff_factor * v.radius_gm : def.wake.cutoff;
  // Automatic skin: what the relative oscillation of large and small particles needs, 0.4 U0/omega
  // (a fraction of the gas displacement amplitude), and at least a tenth of the cutoff; measured
  // best for the paper's cases in docs/performance.md.
  const Gas gas = make_gas(def);
  const AcousticField field = make_field(def, gas);
  g.skin_m = v.skin > 0.0 ? v.skin : std::max({0.1 * g.cutoff_m, 0.4 * std::abs(field.amplitude()) / field.omega(),
                                               20.0 * v.radius_gm});
  return g;
}

void check_volume_geometry(const CaseDef& def, const VolumeGeometry& g) {
  const auto& v = def.volume;
  // Neighbour search radius: wake cutoff or contact range of large particles (4 sigma_g), plus skin.
  const double big_r = v.radius_gm * std::pow(v.sigma_g, 4.0);
  const double search_m = std::max(g.cutoff_m, 4.0 * big_r) + g.skin_m;
  const double n = static_cast<double>(v.count);
  const double entries = n * n * (4.0 / 3.0) * kPi * std::pow(search_m / g.edge_m, 3.0);
  const std::string what = fmt::format(
      "the wake cutoff r_c = {:.4g} m (wake.cutoff_factor x volume.radius_gm, or wake.cutoff) plus the Verlet skin "
      "{:.4g} m (volume.skin; automatic: from acoustic.frequency and the amplitude) is {:.4g} box edges (L = {:.4g} m "
      "from volume.count and volume.concentration)",
      g.cutoff_m, g.skin_m, search_m / g.edge_m, g.edge_m);
  if (search_m > kMaxSearchEdges * g.edge_m)
    throw ConfigError(fmt::format("{}; accepted at most {:g} box edges", what, kMaxSearchEdges));
  if (entries > kMaxNeighbourEntries)
    throw ConfigError(fmt::format("{}: the neighbour list would hold about {:.3g} entries; accepted at most {:.3g}",
                                  what, entries, kMaxNeighbourEntries));
}

Particles sample_volume_particles(const CaseDef& def, const PhysicsSet& physics, const VolumeGeometry& geo) {
  const auto& v = def.volume;
  const auto n = static_cast<std::size_t>(v.count);
  std::mt19937_64 rng(static_cast<std::uint64_t>(def.run.seed));
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, geo.edge_m);
  std::vector<double> radius(n);
  for (double& r : radius) r = v.radius_gm * std::exp(std::log(v.sigma_g) * normal(rng));
  const double r_max = *std::max_element(radius.begin(), radius.end());
  if (2.0 * r_max >= geo.edge_m)
    throw ConfigError(fmt::format("volume.count = {}: the box edge L = {:.3g} m is not larger than the largest "
                                  "particle (diameter {:.3g} m); use more particles", v.count, geo.edge_m, 2 * r_max));

  // Rejection of overlaps on a hash grid of cells 2 R_max wide.
  const double cell = 2.0 * r_max;
  // At most 2^20 cells per edge, so that the cell key cannot overflow (coarser cells stay correct).
  const auto cells = static_cast<std::int64_t>(std::clamp(std::floor(geo.edge_m / cell), 1.0, 1048576.0));
  const double cell_w = geo.edge_m / static_cast<double>(cells);
  auto key = [&](std::int64_t a, std::int64_t b, std::int64_t c) {
    auto w = [&](std::int64_t q) { return ((q % cells) + cells) % cells; };
    return (w(a) * cells + w(b)) * cells + w(c);
  };
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> grid;
  const Box box = Box::cube(geo.edge_m);
  Particles p;
  p.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int attempt = 0;; ++attempt) {
      if (attempt > 1000)
        throw ConfigError(fmt::format("volume.concentration = {:g}: cannot place particle {} without overlap",
                                      v.concentration, i));
      const Vec3 x{uniform(rng), uniform(rng), uniform(rng)};
      const auto a = static_cast<std::int64_t>(x.x / cell_w), b = static_cast<std::int64_t>(x.y / cell_w),
                 c = static_cast<std::int64_t>(x.z / cell_w);
      bool free = true;
      for (std::int64_t da = -1; da <= 1 && free; ++da)
        for (std::int64_t db = -1; db <= 1 && free; ++db)
          for (std::int64_t dc = -1; dc <= 1 && free; ++dc) {
            const auto it = grid.find(key(a + da, b + db, c + dc));
            if (it == grid.end()) continue;
            for (std::uint32_t j : it->second) {
              const Vec3 d = box.minimum_image(x - p.position(j));
              const double s = radius[i] + p.radius[j];
              if (dot(d, d) <= s * s) { free = false; break; }
            }
          }
      if (!free) continue;
      grid[key(a, b, c)].push_back(static_cast<std::uint32_t>(i));
      p.push_back(x, initial_velocity(physics, radius[i], v.density), radius[i], v.density, static_cast<std::int64_t>(i));
      break;
    }
  }
  return p;
}

Simulation make_volume_simulation(const CaseDef& def) {
  const VolumeGeometry geo = volume_geometry(def);
  check_volume_geometry(def, geo);
  PhysicsSet physics = make_physics(def, geo.cutoff_m);
  Particles p = sample_volume_particles(def, physics, geo);
  const auto smallest = std::min_element(p.radius.begin(), p.radius.end());
  check_verlet_step(def, *smallest, def.volume.density);
  // Averaged steps keep within the 5 % of the skin that the Verlet test leaves for one step.
  auto integrator = make_integrator(def, physics, 0.04 * geo.skin_m, geo.cutoff_m);
  Simulation sim(std::move(p), Box::cube(geo.edge_m), std::move(physics), std::move(integrator), time_step(def),
                 std::make_unique<VerletCellStrategy>(VerletParams{geo.cutoff_m, geo.skin_m}));
  sim.enable_timing(true);
  return sim;
}

}  // namespace sonodem
