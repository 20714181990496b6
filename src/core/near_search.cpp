#include "core/near_search.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace sonodem {

void find_near_all(const Particles& p, std::uint32_t m, double L, int images, double search_r, std::vector<Near>& out) {
  const std::size_t n = p.size();
  const int threads = n >= 16384 ? omp_get_max_threads() : 1;
  std::vector<std::vector<Near>> part(static_cast<std::size_t>(threads));
  const double xm = p.x[m], ym = p.y[m], zm = p.z[m], r2_max = search_r * search_r;
#pragma omp parallel for num_threads(threads) schedule(static, 1)
  for (int t = 0; t < threads; ++t) {
    const std::size_t j0 = n * static_cast<std::size_t>(t) / threads, j1 = n * static_cast<std::size_t>(t + 1) / threads;
    const auto base = [L](double v) { return L > 0.0 ? static_cast<int>(std::nearbyint(v / L)) : 0; };
    for (std::size_t j = j0; j < j1; ++j) {
      const double dx = xm - p.x[j], dy = ym - p.y[j], dz = zm - p.z[j];
      const int ba = base(dx), bb = base(dy), bc = base(dz);
      for (int a = ba - images; a <= ba + images; ++a)
        for (int b = bb - images; b <= bb + images; ++b)
          for (int c = bc - images; c <= bc + images; ++c) {
            if (j == m && a == 0 && b == 0 && c == 0) continue;
            const double rx = dx - a * L, ry = dy - b * L, rz = dz - c * L;
            const double r2 = rx * rx + ry * ry + rz * rz;
            if (r2 <= r2_max) part[t].push_back({static_cast<std::uint32_t>(j), a, b, c, r2});
          }
    }
  }
  out.clear();
  for (const auto& v : part) out.insert(out.end(), v.begin(), v.end());
}

bool NearGrid::bin(const Particles& p, double L, int images, double search_r, std::vector<std::uint32_t>& cell_of,
                   std::vector<std::uint32_t>& order) {
  const std::size_t n = p.size();
  if (L <= 0.0 || images != 0 || n > UINT32_MAX) return false;
  const double cap = std::max(1.0, std::floor(std::cbrt(static_cast<double>(n))));
  cells_ = static_cast<int>(std::min(std::floor(L / (1.01 * search_r)), cap));
  if (cells_ < 3) return false;
  L_ = L;
  cell_ = L / cells_;
  cell_of.resize(n);
  start_.assign(static_cast<std::size_t>(cells_) * cells_ * cells_ + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of[i] = static_cast<std::uint32_t>(index(coord(p.x[i]), coord(p.y[i]), coord(p.z[i])));
    ++start_[cell_of[i] + 1];
  }
  std::partial_sum(start_.begin(), start_.end(), start_.begin());
  order.resize(n);
  std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
  for (std::uint32_t i = 0; i < n; ++i) order[fill[cell_of[i]]++] = i;
  order_ = order.data();
  return true;
}

void NearGrid::find(const Particles& p, std::uint32_t m, double search_r, std::vector<Near>& out) const {
  out.clear();
  const double xm = p.x[m], ym = p.y[m], zm = p.z[m], r2_max = search_r * search_r;
  const auto base = [this](double v) { return static_cast<int>(std::nearbyint(v / L_)); };
  const int a0 = coord(xm), b0 = coord(ym), c0 = coord(zm);
  for (int da = -1; da <= 1; ++da)
    for (int db = -1; db <= 1; ++db)
      for (int dc = -1; dc <= 1; ++dc) {
        const std::size_t cell = index(wrap(a0 + da), wrap(b0 + db), wrap(c0 + dc));
        for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k) {
          const std::uint32_t j = order_[k];
          const double dx = xm - p.x[j], dy = ym - p.y[j], dz = zm - p.z[j];
          const int a = base(dx), b = base(dy), c = base(dz);
          if (j == m && a == 0 && b == 0 && c == 0) continue;
          const double rx = dx - a * L_, ry = dy - b * L_, rz = dz - c * L_;
          const double r2 = rx * rx + ry * ry + rz * rz;
          if (r2 <= r2_max) out.push_back({j, a, b, c, r2});
        }
      }
  std::sort(out.begin(), out.end(), [](const Near& x, const Near& y) { return x.j < y.j; });
}

int NearGrid::coord(double v) const {
  const double w = v - L_ * std::floor(v / L_);
  return std::clamp(static_cast<int>(std::floor(w / cell_)), 0, cells_ - 1);
}

}  // namespace sonodem
