// Renewing rows of the Verlet list instead of rebuilding it (docs/volume.md, "Renewed rows").
//
// The rebuild test is set by the two particles that took most of the skin. In a large volume
// those are few: a merged particle (it moves to the centre of mass of its cluster, grows and, in
// the averaged integrator, oscillates with its new size) or one of the fastest drifters (the
// largest particles settle a skin in a period or two). In a 10^5-particle volume most builds
// followed a merge, the rest such a drifter. Instead, those particles get fresh rows now, as if
// the list were built for them at this moment:
//   the reference of a renewed particle m is its position now, so it takes nothing of the skin;
//   a partner j has taken take_j since the build, so m lists it within the usual reach plus
//   take_j. The pair then stays listed while take_m + take_j stays below the skin, as every
//   other pair does: |d(t)| >= |d(now)| - take_m(t) - take_j(t) - take_j(now).
// m is entered in its partners' rows at the opposite image, its old entries are dropped, and its
// contact candidates are found the same way. The search bins every particle into cells once
// (O(N)) and then reads the cells around each renewed particle (NearGrid). Every process of an
// MPI run holds every position and makes the same merges, so it makes the same decisions, and
// fills only its own rows.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/verlet_list.hpp"

namespace sonodem {

namespace {
struct Near {  // a particle j at image (a, b, c), r2 [m^2] from the renewed one
  std::uint32_t j;
  int a, b, c;
  double r2;
};

// Every image of every particle j within `search_r` [m] of particle m (not m itself at zero
// image), in order of j and image: blocks of j on the threads, appended in order. O(N): for boxes
// too small for NearGrid.
void find_near_all(const Particles& p, std::uint32_t m, double L, int images, double search_r,
                   std::vector<Near>& out) {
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

// The same search through cells of the current wrapped positions, binned once per renewal: a
// renewed particle reads its 27 cells (a few hundred particles) instead of all N, so that renewing
// costs O(N) once plus O(1) per particle. Where search_r < L/2 only the minimum image of a pair
// can be within reach (images == 0), and cells at least search_r wide (with 1 % to spare for the
// rounding of the wrap) hold every particle within reach of m in m's cell and the 26 around it;
// with at least 3 cells per edge those 27 are distinct, so no particle is seen twice. Each
// candidate's image and r2 are computed by find_near_all's arithmetic and the result is put in
// its order (by j): the rows come out exactly as the O(N) search makes them.
class NearGrid {
 public:
  // False (and the caller searches all particles) where the conditions above do not hold.
  bool bin(const Particles& p, double L, int images, double search_r, std::vector<std::uint32_t>& cell_of,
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

  void find(const Particles& p, std::uint32_t m, double search_r, std::vector<Near>& out) const {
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

 private:
  // The cell of a coordinate after the wrap into [0, L) (unwrapped between builds) [m].
  int coord(double v) const {
    const double w = v - L_ * std::floor(v / L_);
    return std::clamp(static_cast<int>(std::floor(w / cell_)), 0, cells_ - 1);
  }
  int wrap(int a) const { return a < 0 ? a + cells_ : (a >= cells_ ? a - cells_ : a); }
  std::size_t index(int a, int b, int c) const { return (static_cast<std::size_t>(a) * cells_ + b) * cells_ + c; }
  int cells_ = 0;
  double L_ = 0.0, cell_ = 0.0;
  std::vector<std::uint32_t> start_;
  const std::uint32_t* order_ = nullptr;
};
}  // namespace

bool VerletCellStrategy::renew_fastest(const Particles& p, const Box& box, NeighbourList& list) {
  const std::size_t n = p.size();
  if (n < 3 || margin_m_ > built_margin_m_) return false;
  const Vec3 mean = mean_displacement(p, true);
  std::vector<double> taken(n);
  for (std::size_t j = 0; j < n; ++j) taken[j] = take(p, j, mean);
  // The few that took most (ties by index: the same choice on every process and thread count).
  const std::size_t most = std::min(n, max_renewed(n) + 2);
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(most), order.end(),
                    [&](std::uint32_t a, std::uint32_t b) { return taken[a] != taken[b] ? taken[a] > taken[b] : a < b; });
  // The fewest k for which the two largest takes of the others fit, as in needs_rebuild.
  for (std::size_t k = 1; k + 1 < most; ++k) {
    if (taken[order[k]] + taken[order[k + 1]] > 0.95 * params_.skin_m) continue;
    std::vector<char> renewed(n, 0);
    for (std::size_t t = 0; t < k; ++t) renewed[order[t]] = 1;
    renew(p, box, list, renewed, false);
    return true;
  }
  return false;
}

void VerletCellStrategy::renew(const Particles& p, const Box& box, NeighbourList& list, const std::vector<char>& renewed,
                               bool dropped) {
  const std::size_t n = p.size();
  std::vector<std::uint32_t> fresh;
  for (std::uint32_t m = 0; m < n; ++m)
    if (renewed[m]) fresh.push_back(m);
  const Vec3 mean = mean_displacement(p, true);
  for (const std::uint32_t m : fresh) {  // m starts afresh: nothing of the skin taken
    ref_x_[m] = p.x[m] - mean.x; ref_y_[m] = p.y[m] - mean.y; ref_z_[m] = p.z[m] - mean.z;
    ref_r_[m] = p.radius[m];
  }
  std::vector<double> taken(n);
  for (std::size_t j = 0; j < n; ++j) taken[j] = take(p, j, mean);
  const double max_taken = *std::max_element(taken.begin(), taken.end());
  const double r_max = *std::max_element(p.radius.begin(), p.radius.end());

  // The reaches of build(), at the margin the list was built with.
  const double skin = params_.skin_m, reach = skin + built_margin_m_;
  const double wake_r = params_.cutoff_m > 0.0 ? params_.cutoff_m + reach : 0.0;
  const double search_r = std::max(wake_r, 2.0 * r_max + reach) + max_taken;
  const double L = box.periodic ? box.edge : 0.0;
  // Below half the box edge only the minimum image can be within reach.
  const int images = L > 0.0 && search_r >= 0.5 * L ? static_cast<int>(std::ceil(search_r / L)) + 1 : 0;
  const bool margins = bounds_ && built_margin_m_ > 0.0;
  const auto owned = [&](std::size_t i) { return !rank_of_ || owner_[i] == rank_; };

  std::erase_if(contacts_, [&](const ContactPair& c) { return renewed[c.i] || renewed[c.j]; });
  std::vector<NeighbourList::Addition> added;
  std::vector<Near> near;
  // One renewed particle: all N searched once are cheaper than binning them.
  NearGrid grid;
  const bool binned = fresh.size() > 1 && grid.bin(p, L, images, search_r, cell_of_, order_);
  for (const std::uint32_t m : fresh) {
    if (binned)
      grid.find(p, m, search_r, near);
    else
      find_near_all(p, m, L, images, search_r, near);
    const auto [em, hm] = margins ? bounds_(p.radius[m], p.density[m]) : std::pair{0.0, 0.0};
    for (const Near& f : near) {
      const std::uint32_t j = f.j;
      // As in build(): the pair's own margin replaces the largest one, never beyond it (a larger
      // pair margin raises the integrator's margin, and the list is built anew).
      double less = 0.0;
      if (margins) {
        const auto [ej, hj] = bounds_(p.radius[j], p.density[j]);
        less = std::max(0.0, built_margin_m_ - std::min(em + ej, hm + hj));
      }
      const double more = renewed[j] ? 0.0 : taken[j];
      const double wake = wake_r > 0.0 ? wake_r - less + more : 0.0;
      if (f.r2 <= wake * wake) {
        list.fit(j, f.a, f.b, f.c);  // on every process, whose rows it is in
        list.fit(m, -f.a, -f.b, -f.c);
        if (owned(m)) added.push_back({m, j, f.a, f.b, f.c});
        if (!renewed[j] && owned(j)) added.push_back({j, m, -f.a, -f.b, -f.c});
      }
      const double contact = p.radius[m] + p.radius[j] + reach - less + more;
      if (j != m && f.r2 <= contact * contact) {
        const ContactPair pair{std::min(m, j), std::max(m, j)};
        if (owned(pair.i)) contacts_.push_back(pair);
      }
    }
  }
  std::stable_sort(added.begin(), added.end(),
                   [](const NeighbourList::Addition& x, const NeighbourList::Addition& y) { return x.row < y.row; });
  if (!dropped) list.drop(renewed);
  list.append(added);
  std::sort(contacts_.begin(), contacts_.end(), [](const ContactPair& a, const ContactPair& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  contacts_.erase(std::unique(contacts_.begin(), contacts_.end()), contacts_.end());
  renewals_ += static_cast<std::int64_t>(fresh.size());
}

}  // namespace sonodem
