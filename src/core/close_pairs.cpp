#include "core/close_pairs.hpp"
#include "core/close_pairs_avx512.hpp"

#include <omp.h>

#include <algorithm>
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
  const PackedEntries e = list.packed();
  // Each row in two passes: the test of every entry, whose only store is the index of a close
  // entry (no branch, no store that may alias the inputs), then the close entries appended in order.
#ifdef SONODEM_CLOSE_AVX512
  records_.resize(8 * n);  // {x, y, z, R, amplitudes}: one 64-byte record per particle
#pragma omp parallel for schedule(static) if (n >= kMinParallelRows)
  for (std::size_t i = 0; i < n; ++i) {
    double* r = &records_[8 * i];
    r[0] = p.x[i]; r[1] = p.y[i]; r[2] = p.z[i]; r[3] = p.radius[i];
    for (int c = 0; c < 4; ++c) r[4 + c] = amplitude[4 * i + c];
  }
  auto test_row = [&](std::size_t i, std::uint32_t kb, std::uint32_t ke, std::uint32_t* hit) {
    return avx512::close_row(records_.data(), e, &records_[8 * i], kb, ke, contact, reach, hit);
  };
#else
  auto test_row = [&](std::size_t i, std::uint32_t kb, std::uint32_t ke, std::uint32_t* hit) {
    const double* amp = amplitude.data();
    const double a0 = amp[4 * i], a1 = amp[4 * i + 1], a2i = amp[4 * i + 2], a3 = amp[4 * i + 3];
    const double xi = p.x[i], yi = p.y[i], zi = p.z[i], ri = p.radius[i];
    std::uint32_t found = 0;
    for (std::uint32_t k = kb; k < ke; ++k) {
      const std::uint32_t w = e.word[k], j = w & e.index_mask, im = w >> e.image_shift;
      const double* aj = amp + 4 * static_cast<std::size_t>(j);
      const double d0 = a0 - aj[0], d1 = a1 - aj[1], d2 = a2i - aj[2], d3 = a3 - aj[3];
      const double a2 = d0 * d0 + d1 * d1 + d2 * d2 + d3 * d3;
      const double r = ri + p.radius[j];
      const double dx = xi - p.x[j] - e.shift_of[im & e.field_mask];
      const double dy = yi - p.y[j] - e.shift_of[(im >> e.image_bits) & e.field_mask];
      const double dz = zi - p.z[j] - e.shift_of[(im >> (2 * e.image_bits)) & e.field_mask];
      hit[found] = k;
      found += (a2 > contact * r * r) & (dx * dx + dy * dy + dz * dz < reach * a2);
    }
    return found;
  };
#endif
  auto rows = [&](std::size_t i0, std::size_t i1, NeighbourList& out, std::vector<std::uint32_t>& hits) {
    for (std::size_t i = i0; i < i1; ++i) {
      const std::uint32_t kb = list.begin(i), ke = list.end(i);
      hits.resize(std::max<std::size_t>(hits.size(), ke - kb + NeighbourList::kPadding));
      const std::uint32_t found = test_row(i, kb, ke, hits.data());
      for (std::uint32_t h = 0; h < found; ++h) {
        const std::uint32_t k = hits[h];
        const auto im = list.image(k);
        out.add(list.partner(k), im[0], im[1], im[2]);
      }
      if (found > 0) slot_[i] = 0;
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
    std::vector<std::uint32_t> hits;
    rows(i0, i1, blocks_[t], hits);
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
