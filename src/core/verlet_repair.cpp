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
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

#include "core/near_search.hpp"
#include "core/verlet_list.hpp"

namespace sonodem {

bool VerletCellStrategy::renew_fastest(const Particles& p, const Box& box, NeighbourList& list) {
  const std::size_t n = p.size();
  if (n < 3 || margin_m_ > built_margin_m_) return false;
  Takes now = takes(p);
  const std::vector<double>& taken = now.taken;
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
    for (std::size_t r = 0; r < k; ++r) renewed[order[r]] = 1;
    renew(p, box, list, renewed, false, std::move(now));
    return true;
  }
  return false;
}

VerletCellStrategy::Takes VerletCellStrategy::takes(const Particles& p) const {
  Takes t{mean_displacement(p, true), std::vector<double>(p.size())};
  for (std::size_t j = 0; j < p.size(); ++j) t.taken[j] = take(p, j, t.mean);
  return t;
}

void VerletCellStrategy::renew(const Particles& p, const Box& box, NeighbourList& list, const std::vector<char>& renewed,
                               bool dropped, Takes t) {
  const std::size_t n = p.size();
  std::vector<std::uint32_t> fresh;
  for (std::uint32_t m = 0; m < n; ++m)
    if (renewed[m]) fresh.push_back(m);
  const Vec3 mean = t.mean;
  std::vector<double>& taken = t.taken;
  for (const std::uint32_t m : fresh) {  // m starts afresh: nothing of the skin taken
    ref_x_[m] = p.x[m] - mean.x; ref_y_[m] = p.y[m] - mean.y; ref_z_[m] = p.z[m] - mean.z;
    ref_r_[m] = p.radius[m];
    taken[m] = take(p, m, mean);
  }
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
