#include "physics/wake.hpp"

#include <limits>

namespace sonodem {

namespace {
constexpr std::size_t kParallelThreshold = 256;
}  // namespace

void Wake::accumulate(const EffectContext& ctx, EffectSums& sums) const {
  const Particles& p = ctx.particles;
  const std::size_t n = p.size();
  eux_.resize(n); euy_.resize(n); euz_.resize(n); k_.resize(n); a0_.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const WakeSource s = make_wake_source({ctx.slip_x[j], ctx.slip_y[j], ctx.slip_z[j]}, p.radius[j], ctx.drag);
    eux_[j] = s.e_u.x; euy_[j] = s.e_u.y; euz_[j] = s.e_u.z; k_[j] = s.k; a0_[j] = s.a0;
  }
  const double sigma = tangential_sign(params_.tangential);
  // No infinities here: this file is compiled with -ffast-math (finite math only).
  const double rc2 = params_.cutoff_m > 0.0 ? params_.cutoff_m * params_.cutoff_m : std::numeric_limits<double>::max();
  const NeighbourList& nl = ctx.neighbours;
  const double *px = p.x.data(), *py = p.y.data(), *pz = p.z.data();
  const double *eux = eux_.data(), *euy = euy_.data(), *euz = euz_.data(), *kk = k_.data(), *aa = a0_.data();
  std::uint64_t evaluated = 0;

  // Gather: each i sums its own partners in list order, so the result does not depend on how
  // the rows are split between threads. Within a run the partners are consecutive in memory.
  auto row = [&](std::size_t i) -> std::uint64_t {
    double wx = 0.0, wy = 0.0, wz = 0.0;
    std::uint64_t count = 0;
    for (std::uint32_t r = nl.begin(i); r < nl.end(i); ++r) {
      const Vec3 shift = nl.run_shift(r);
      const double xi = px[i] - shift.x, yi = py[i] - shift.y, zi = pz[i] - shift.z;
      const std::uint32_t jb = nl.run_first(r), je = jb + nl.run_count(r);
#pragma omp simd reduction(+ : wx, wy, wz, count)
      for (std::uint32_t j = jb; j < je; ++j) {
        const double dx = xi - px[j], dy = yi - py[j], dz = zi - pz[j];
        const double r2 = dx * dx + dy * dy + dz * dz;
        const bool inside = r2 <= rc2 && aa[j] != 0.0;
        const double rr = std::sqrt(r2);
        const double inv_r = inside ? 1.0 / rr : 0.0;
        const double c = (dx * eux[j] + dy * euy[j] + dz * euz[j]) * inv_r;
        const double kr = kk[j] * rr;
        const double a = kr * (1.0 - c);
        const double e = std::exp(-a);
        // 1 - E without cancellation for small a (series to a^5, error below 1e-15 relative).
        const double one_minus_e =
            a < 1e-3 ? a * (1.0 - a * (0.5 - a * (1.0 / 6.0 - a * (1.0 / 24.0 - a * (1.0 / 120.0))))) : 1.0 - e;
        const double a0 = inside ? aa[j] : 0.0;
        const double w_r = a0 * inv_r * inv_r * (one_minus_e - e * kr * (1.0 + c));
        const double w_t = sigma * a0 * kk[j] * e * inv_r;
        const double radial = (w_r + w_t * c) * inv_r;  // coefficient of the vector r
        wx += radial * dx - w_t * eux[j];
        wy += radial * dy - w_t * euy[j];
        wz += radial * dz - w_t * euz[j];
        count += inside ? 1u : 0u;
      }
    }
    sums.wx[i] += wx; sums.wy[i] += wy; sums.wz[i] += wz;
    return count;
  };
  // A parallel region costs microseconds even when it runs on one thread: small systems
  // (pair cases, which run many in parallel) stay serial.
  if (n >= kParallelThreshold) {
#pragma omp parallel for schedule(static) reduction(+ : evaluated)
    for (std::size_t i = 0; i < n; ++i) evaluated += row(i);
  } else {
    for (std::size_t i = 0; i < n; ++i) evaluated += row(i);
  }
  sums.pair_evaluations += evaluated;
}

}  // namespace sonodem
