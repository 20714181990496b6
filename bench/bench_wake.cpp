// Wake pair evaluations per second: the reference scalar form, and the gather kernel over
// contiguous neighbours as the simulation runs it.
#include <benchmark/benchmark.h>

#include <random>

#include "core/simulation.hpp"
#include "physics/streaming_wake.hpp"
#include "physics/wake.hpp"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "physics/wake_avx512.hpp"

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

namespace {
// N fly-ash particles in an open millimetre cube, every other particle a partner (all pairs), with
// one wake effect: the gather kernel as the step runs it, in pairs per second.
void all_pairs_wake(benchmark::State& state, std::unique_ptr<Effect> wake) {
  const auto n = static_cast<std::size_t>(state.range(0));
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0.0, 1e-3), v(-0.05, 0.05);
  Particles p;
  for (std::size_t i = 0; i < n; ++i) p.push_back({u(rng), u(rng), u(rng)}, {v(rng), v(rng), v(rng)}, 0.8e-6, 2236.66, i);
  PhysicsSet ps;
  ps.field = AcousticField(AcousticParams{1400.0, 1.218, WaveKind::travelling, 0.0}, ps.gas);
  ps.drag = Drag::make(DragLaw::oseen, ps.gas);
  ps.effects.push_back(std::move(wake));
  Simulation sim(std::move(p), Box::open(), std::move(ps), IntegratorKind::exponential, 1e-6);
  for (auto _ : state) sim.evaluate(0.0);
  state.counters["pairs/s"] = benchmark::Counter(static_cast<double>(sim.counters().pair_evaluations),
                                                 benchmark::Counter::kIsRate);
}
}  // namespace

static void BM_WakeKernelAllPairs(benchmark::State& state) {
  all_pairs_wake(state, std::make_unique<Wake>(WakeParams{TangentialConvention::paper, 0.0}));
}
BENCHMARK(BM_WakeKernelAllPairs)->Arg(256)->Arg(1024)->Unit(benchmark::kMicrosecond);

// The same particles with wake.model = "streaming" (docs/model.md 5.2); range(1) = 1 adds u1.
static void BM_StreamingWakeKernelAllPairs(benchmark::State& state) {
  all_pairs_wake(state, std::make_unique<StreamingWake>(
                            StreamingWakeParams{0.0, state.range(1) != 0, default_streaming_table()}));
}
BENCHMARK(BM_StreamingWakeKernelAllPairs)->Args({256, 0})->Args({1024, 0})->Args({1024, 1})->Unit(benchmark::kMicrosecond);

// The bare kernel on contiguous partner data (no gathers, no list): the ceiling for the step.
static void BM_WakeKernelContiguous(benchmark::State& state) {
  const int n = 354;  // partners per particle of the 333-particle a = 720 case
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-0.6e-3, 0.6e-3), e(-1.0, 1.0);
  std::vector<double> dx(n), dy(n), dz(n), ux(n), uy(n), uz(n), k(n), a0(n);
  const Drag drag = Drag::make(DragLaw::oseen, Gas{});
  for (int q = 0; q < n; ++q) {
    dx[q] = u(rng); dy[q] = u(rng); dz[q] = u(rng);
    const WakeSource s = make_wake_source({0.2 * e(rng), 0.01 * e(rng), 0.01 * e(rng)}, 0.8e-6, drag);
    ux[q] = s.e_u.x; uy[q] = s.e_u.y; uz[q] = s.e_u.z; k[q] = s.k; a0[q] = s.a0;
  }
  const double sigma = -1.0, rc2 = 0.576e-3 * 0.576e-3;
  std::uint64_t inside_total = 0;
  double shift = 0.0;
  for (auto _ : state) {
    double wx = 0.0, wy = 0.0, wz = 0.0;
    std::uint64_t inside_n = 0;
    shift += 1e-12;
#pragma omp simd reduction(+ : wx, wy, wz, inside_n)
    for (int q = 0; q < n; ++q) {
      const double x = dx[q] + shift, y = dy[q], z = dz[q];
      const double r2 = x * x + y * y + z * z;
      const bool inside = r2 <= rc2;
      const double rr = std::sqrt(r2);
      const double inv_r = inside ? 1.0 / rr : 0.0;
      const double c = (x * ux[q] + y * uy[q] + z * uz[q]) * inv_r;
      const double kr = k[q] * rr, a = kr * (1.0 - c), ex = std::exp(-a);
      const double ome = a < 1e-3 ? a * (1.0 - a * (0.5 - a * (1.0 / 6.0 - a * (1.0 / 24.0 - a / 120.0)))) : 1.0 - ex;
      const double aq = inside ? a0[q] : 0.0;
      const double w_r = aq * inv_r * inv_r * (ome - ex * kr * (1.0 + c)), w_t = sigma * aq * k[q] * ex * inv_r;
      const double radial = (w_r + w_t * c) * inv_r;
      wx += radial * x - w_t * ux[q];
      wy += radial * y - w_t * uy[q];
      wz += radial * z - w_t * uz[q];
      inside_n += inside ? 1u : 0u;
    }
    inside_total += inside_n;
    benchmark::DoNotOptimize(wx + wy + wz);
  }
  state.counters["pairs/s"] = benchmark::Counter(static_cast<double>(inside_total), benchmark::Counter::kIsRate);
  state.counters["entries/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * n, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WakeKernelContiguous);

#ifdef SONODEM_WAKE_AVX512
// The AVX-512 row kernel on contiguous neighbours (partners 0..n-1, no shifts), all within r_c:
// the ceiling for the same code in the full step.
static void BM_WakeRowAvx512Contiguous(benchmark::State& state) {
  const int n = 352;
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g;
  const Drag drag = Drag::make(DragLaw::oseen, Gas{});
  std::vector<double> storage(8 * n + 8);
  double* rec = storage.data() + (8 - (reinterpret_cast<std::uintptr_t>(storage.data()) / 8) % 8) % 8;
  for (int q = 0; q < n; ++q) {
    Vec3 d{g(rng), g(rng), g(rng)};
    d = (0.5e-3 * std::cbrt(std::uniform_real_distribution<double>(0.001, 1.0)(rng)) / norm(d)) * d;  // inside r_c
    const WakeSource s = make_wake_source({0.2 * g(rng), 0.01 * g(rng), 0.01 * g(rng)}, 0.8e-6, drag);
    const double r[8] = {d.x, d.y, d.z, s.e_u.x, s.e_u.y, s.e_u.z, s.k, s.a0};
    std::copy(r, r + 8, rec + 8 * q);
  }
  NeighbourList row;  // partners 0 .. n-1 at zero shift, packed as the simulation packs them
  for (int q = 0; q < n; ++q) row.add(static_cast<std::uint32_t>(q), 0, 0, 0);
  row.close_row();
  row.finish();
  const PackedEntries entries = row.packed();
  std::uint64_t pairs = 0;
  double xi = 0.0;
  for (auto _ : state) {
    double w[3];
    xi += 1e-15;
    pairs += avx512::wake_row(rec, entries, xi, 0.0, 0.0, 0, n, 0.576e-3 * 0.576e-3, -1.0, w);
    benchmark::DoNotOptimize(w[0] + w[1] + w[2]);
  }
  state.counters["pairs/s"] = benchmark::Counter(static_cast<double>(pairs), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WakeRowAvx512Contiguous);
#endif
