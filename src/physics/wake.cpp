#include "physics/wake.hpp"

// GCC 12 warns about the undefined pass-through operand inside its own AVX-512 intrinsics.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "physics/wake_avx512.hpp"

#include <limits>

namespace sonodem {

namespace {
constexpr std::size_t kParallelThreshold = 256;
constexpr std::uint32_t kShortRow = 2;  // rows of one partner (the pair cases) keep the reference form

// Rows of one partner (pair cases, close-pair members with one close partner): the reference form. Longer rows go to the
// vector kernel even when they fill only part of a vector: at 2-7 partners (the close pairs of
// the a = 720 volumes) it beats the scalar form pair by pair (333-particle volume: 8 %).
std::uint64_t wake_row_scalar(const NeighbourList& nl, const Particles& p, std::size_t i, const double* eux,
                              const double* euy, const double* euz, const double* k, const double* a0, double rc2,
                              double sigma, double* w) {
  Vec3 sum;
  std::uint64_t count = 0;
  nl.for_each_partner(i, [&](std::uint32_t j, const Vec3& shift) {
    const Vec3 r = p.position(i) - (p.position(j) + shift);
    if (dot(r, r) > rc2 || a0[j] == 0.0) return;
    sum += wake_velocity(r, WakeSource{{eux[j], euy[j], euz[j]}, k[j], a0[j]}, sigma);
    ++count;
  });
  w[0] = sum.x; w[1] = sum.y; w[2] = sum.z;
  return count;
}

#ifndef SONODEM_WAKE_AVX512
// Everything the row kernel reads; restrict-qualified so that the compiler keeps it in registers.
struct WakeRowData {
  PackedEntries entries;
  const double* __restrict px;
  const double* __restrict py;
  const double* __restrict pz;
  const double* __restrict eux;
  const double* __restrict euy;
  const double* __restrict euz;
  const double* __restrict k;
  const double* __restrict a0;
  double rc2, sigma;
};

// The wake at particle i from its partners kb .. ke-1 (docs/model.md section 5); returns the number of
// pairs within the cutoff. The loop runs to a whole number of 8-lane vectors, reading into the
// list's padding and masking those lanes off, so that no scalar remainder (with scalar exp) runs. A plain function over restrict pointers: as a lambda over captured
// pointers GCC vectorises it with per-lane address arithmetic and runs it four times slower.
std::uint64_t wake_row(const WakeRowData& d, std::size_t i, std::int64_t kb, std::int64_t ke, double* w) {
  const std::uint32_t* __restrict word = d.entries.word;
  const double* __restrict shift_of = d.entries.shift_of;
  const std::uint32_t index_mask = d.entries.index_mask, field_mask = d.entries.field_mask;
  const int at_x = d.entries.image_shift, at_y = at_x + d.entries.image_bits, at_z = at_y + d.entries.image_bits;
  const double *__restrict px = d.px, *__restrict py = d.py, *__restrict pz = d.pz;
  const double *__restrict eux = d.eux, *__restrict euy = d.euy, *__restrict euz = d.euz;
  const double *__restrict kk = d.k, *__restrict aa = d.a0;
  const double rc2 = d.rc2, sigma = d.sigma, xi = px[i], yi = py[i], zi = pz[i];
  double wx = 0.0, wy = 0.0, wz = 0.0;
  std::uint64_t count = 0;
  const std::int64_t kv = NeighbourList::padded_end(kb, ke);
#pragma omp simd reduction(+ : wx, wy, wz, count) simdlen(8)
  for (std::int64_t q = kb; q < kv; ++q) {
    const std::uint32_t wq = word[q], j = wq & index_mask;
    const double sx = shift_of[(wq >> at_x) & field_mask], sy = shift_of[(wq >> at_y) & field_mask],
                 sz = shift_of[(wq >> at_z) & field_mask];
    const double dx = xi - px[j] - sx, dy = yi - py[j] - sy, dz = zi - pz[j] - sz;
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double a0 = aa[j];
    const bool inside = q < ke && r2 <= rc2 && a0 != 0.0;
    const double rr = std::sqrt(r2);
    const double inv_r = inside ? 1.0 / rr : 0.0;
    const double ux = eux[j], uy = euy[j], uz = euz[j], k = kk[j];
    const double c = (dx * ux + dy * uy + dz * uz) * inv_r;
    const double kr = k * rr;
    const double a = kr * (1.0 - c);
    const double e = std::exp(-a);
    // 1 - E without cancellation for small a (series to a^5, error below 1e-15 relative).
    const double one_minus_e =
        a < 1e-3 ? a * (1.0 - a * (0.5 - a * (1.0 / 6.0 - a * (1.0 / 24.0 - a * (1.0 / 120.0))))) : 1.0 - e;
    const double a0_in = inside ? a0 : 0.0;
    const double w_r = a0_in * inv_r * inv_r * (one_minus_e - e * kr * (1.0 + c));
    const double w_t = sigma * a0_in * k * e * inv_r;
    const double radial = (w_r + w_t * c) * inv_r;  // coefficient of the vector r
    wx += radial * dx - w_t * ux;
    wy += radial * dy - w_t * uy;
    wz += radial * dz - w_t * uz;
    count += inside ? 1u : 0u;
  }
  w[0] = wx; w[1] = wy; w[2] = wz;
  return count;
}
#endif
}  // namespace

void Wake::accumulate(const EffectContext& ctx, EffectSums& sums) const {
  const Particles& p = ctx.particles;
  const std::size_t n = p.size();
  eux_.resize(n); euy_.resize(n); euz_.resize(n); k_.resize(n); a0_.resize(n);
  for_each_source_parallel(ctx, [&](std::size_t j) {
    const WakeSource s = make_wake_source({ctx.slip_x[j], ctx.slip_y[j], ctx.slip_z[j]}, p.radius[j], ctx.drag);
    eux_[j] = s.e_u.x; euy_[j] = s.e_u.y; euz_[j] = s.e_u.z; k_[j] = s.k; a0_[j] = s.a0;
  });
  const double sigma = tangential_sign(params_.tangential);
  // No infinities here: this file is compiled with -ffast-math (finite math only).
  const double rc2 = params_.cutoff_m > 0.0 ? params_.cutoff_m * params_.cutoff_m : std::numeric_limits<double>::max();
  const NeighbourList& nl = ctx.neighbours;
  std::uint64_t evaluated = 0;
  // Rows of at least one vector of partners go to the vector kernel. Each i sums its own partners
  // in list order (a gather), so the result does not depend on how rows are split among threads.
#ifdef SONODEM_WAKE_AVX512
  // One 64-byte record per source (see wake_avx512.hpp), 64-byte aligned; not needed when every
  // row is short (fewer particles than one vector).
  records_.resize(8 * n);
  double* rec = records_.data();
  if (n > kShortRow)
    for_each_source_parallel(ctx, [&](std::size_t j) {
      double* r = rec + 8 * j;
      r[0] = p.x[j]; r[1] = p.y[j]; r[2] = p.z[j];
      r[3] = eux_[j]; r[4] = euy_[j]; r[5] = euz_[j]; r[6] = k_[j]; r[7] = a0_[j];
    });
  const PackedEntries entries = nl.packed();
  auto long_row = [&](std::size_t i, double* w) {
    return avx512::wake_row(rec, entries, p.x[i], p.y[i], p.z[i], nl.begin(i), nl.end(i), rc2, sigma, w);
  };
#else
  const WakeRowData d{nl.packed(), p.x.data(), p.y.data(), p.z.data(),
                      eux_.data(), euy_.data(), euz_.data(), k_.data(), a0_.data(), rc2, sigma};
  auto long_row = [&](std::size_t i, double* w) { return wake_row(d, i, nl.begin(i), nl.end(i), w); };
#endif
  auto row = [&](std::size_t i) -> std::uint64_t {
    if (!ctx.evaluates(i)) return 0;  // no partners, not renewed (spans) or, under MPI, another rank's row
    double w[3];
    const std::uint64_t count =
        nl.end(i) - nl.begin(i) < kShortRow
            ? wake_row_scalar(nl, p, i, eux_.data(), euy_.data(), euz_.data(), k_.data(), a0_.data(), rc2, sigma, w)
            : long_row(i, w);
    sums.wx[i] += w[0]; sums.wy[i] += w[1]; sums.wz[i] += w[2];
    return count;
  };
  // Dynamic chunks: under MPI the rows this rank owns may be a part of the index range.
  // A parallel region costs microseconds even when it runs on one thread: small systems
  // (pair cases, which run many in parallel) stay serial.
  if (n >= kParallelThreshold) {
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : evaluated)
    for (std::size_t i = 0; i < n; ++i) evaluated += row(i);
  } else {
    for (std::size_t i = 0; i < n; ++i) evaluated += row(i);
  }
  sums.pair_evaluations += evaluated;
}

}  // namespace sonodem
