#include "core/close_pairs.hpp"

#include <omp.h>

#include <cmath>
#include <numbers>

namespace sonodem {

void ClosePairs::select(const Particles& p, const NeighbourList& list,
                        const std::vector<double>& amplitude, int phase_points, const ClosePairParams& params) {
  const std::size_t n = p.size();
  slot_.assign(n, -1);
  list_.clear(list.edge(), 1, n);
  if (params.points <= 1 || list.particles() != n) {
    for (std::size_t i = 0; i < n; ++i) list_.close_row();
    list_.finish();
    finish_members();
    return;
  }
  // sweep A > f max(d - 2 A, R_i + R_j) <=> A > f (R_i + R_j) / sweep and d < (2 + sweep / f) A,
  // with sweep = 2 pi / Q per unit amplitude: compared in squares, no root per entry.
  const double sweep = 2.0 * std::numbers::pi / phase_points, f = params.sweep_fraction;
  const double reach = (2.0 + sweep / f) * (2.0 + sweep / f), contact = (f / sweep) * (f / sweep);
  auto rows = [&](std::size_t i0, std::size_t i1, NeighbourList& out) {
    for (std::size_t i = i0; i < i1; ++i) {
      const double* ai = &amplitude[4 * i];
      for (std::uint32_t k = list.begin(i); k < list.end(i); ++k) {
        const std::uint32_t j = list.partner(k);
        const double* aj = &amplitude[4 * j];
        double a2 = 0.0;
        for (int c = 0; c < 4; ++c) a2 += (ai[c] - aj[c]) * (ai[c] - aj[c]);
        const double r = p.radius[i] + p.radius[j];
        if (a2 <= contact * r * r) continue;
        const Vec3 s = list.shift(k);
        const double dx = p.x[i] - p.x[j] - s.x, dy = p.y[i] - p.y[j] - s.y, dz = p.z[i] - p.z[j] - s.z;
        if (dx * dx + dy * dy + dz * dz >= reach * a2) continue;
        const auto im = list.image(k);
        out.add(j, im[0], im[1], im[2]);
        slot_[i] = 0;
      }
      out.close_row();
    }
  };
  // Contiguous blocks of rows, one per thread, appended in order: the same list on any number
  // of threads.
  const int threads = n >= kMinParallelRows ? omp_get_max_threads() : 1;
  blocks_.resize(static_cast<std::size_t>(threads));
#pragma omp parallel for num_threads(threads) schedule(static, 1)
  for (int t = 0; t < threads; ++t) {
    const std::size_t i0 = n * static_cast<std::size_t>(t) / threads, i1 = n * static_cast<std::size_t>(t + 1) / threads;
    blocks_[t].clear(list.edge(), 1, n);
    rows(i0, i1, blocks_[t]);
  }
  for (const NeighbourList& b : blocks_) list_.append_rows(b);
  list_.finish();
  finish_members();
}

void ClosePairs::finish_members() {
  members_.clear();
  for (std::size_t i = 0; i < slot_.size(); ++i)
    if (slot_[i] >= 0) {
      slot_[i] = static_cast<std::int64_t>(members_.size());
      members_.push_back(static_cast<std::uint32_t>(i));
    }
}

}  // namespace sonodem
