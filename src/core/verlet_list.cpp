#include "core/verlet_list.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <numeric>
#include <tuple>

#include "core/serialize.hpp"

namespace sonodem {

namespace {

int floor_div(int a, int n) { return a >= 0 ? a / n : -((-a + n - 1) / n); }

struct Grid {
  int n = 1;          // cells per edge
  double cell = 0.0;  // cell edge [m]
  int reach = 1;      // cells to visit on each side
  int max_image = 1;  // the farthest periodic image visited, in box edges
  const std::uint32_t* start = nullptr;  // particles of cell c: start[c] .. start[c+1]-1 (sorted)

  std::size_t index(int a, int b, int c) const { return (static_cast<std::size_t>(a) * n + b) * n + c; }
  int coord(double v) const { return std::clamp(static_cast<int>(std::floor(v / cell)), 0, n - 1); }
};

// One block of rows [i0, i1): wake partners within `wake_r`, contact candidates (j > i) within
// R_i + R_j + skin, found within `search_r` of i. Each visited cell is a contiguous range of
// particles (they are sorted by cell): its distances are computed in one vectorisable pass, then
// the partners are appended.
// Rows of particles owned by other ranks (owner[i] != rank) stay empty.
// With per-particle oscillation bounds e, h [m] (averaged integrator, docs/averaged.md 2), a
// pair's margin is min(e_i + e_j, h_i + h_j) (at most `margin`, which wake_r, search_r and skin
// include).
struct PairMargins {
  const double* e = nullptr;
  const double* h = nullptr;
  double margin = 0.0;  // the largest pair margin [m]
};
void build_rows(const Particles& p, const Box& box, const Grid& g, double wake_r, double search_r, double skin,
                const PairMargins& pm, std::size_t i0, std::size_t i1, const int* owner, int rank, NeighbourList& out,
                std::vector<ContactPair>& contacts) {
  const double L = box.edge, search_r2 = search_r * search_r;
  const double *__restrict px = p.x.data(), *__restrict py = p.y.data(), *__restrict pz = p.z.data();
  const double* __restrict radius = p.radius.data();
  std::vector<double> r2(64);
  out.clear(L, g.max_image, p.size());
  for (std::size_t i = i0; i < i1; ++i) {
    if (owner && owner[i] != rank) {
      out.close_row();
      continue;
    }
    const double xi = px[i], yi = py[i], zi = pz[i];
    const int a = g.coord(xi), b = g.coord(yi), c = g.coord(zi);
    for (int na = a - g.reach; na <= a + g.reach; ++na) {
      const int wa = floor_div(na, g.n);
      const double gx = std::max({0.0, na * g.cell - xi, xi - (na + 1) * g.cell});
      for (int nb = b - g.reach; nb <= b + g.reach; ++nb) {
        const int wb = floor_div(nb, g.n);
        const double gy = std::max({0.0, nb * g.cell - yi, yi - (nb + 1) * g.cell});
        for (int nc = c - g.reach; nc <= c + g.reach; ++nc) {
          const double gz = std::max({0.0, nc * g.cell - zi, zi - (nc + 1) * g.cell});
          if (gx * gx + gy * gy + gz * gz > search_r2) continue;  // the whole cell is too far
          const int wc = floor_div(nc, g.n);
          const Vec3 shift{wa * L, wb * L, wc * L};
          const bool zero_shift = wa == 0 && wb == 0 && wc == 0;
          const std::size_t cell = g.index(na - wa * g.n, nb - wb * g.n, nc - wc * g.n);
          const std::uint32_t jb = g.start[cell], m = g.start[cell + 1] - jb;
          if (r2.size() < m) r2.resize(m);
          double* __restrict d2 = r2.data();
          const double sxi = xi - shift.x, syi = yi - shift.y, szi = zi - shift.z;
#pragma omp simd
          for (std::uint32_t t = 0; t < m; ++t) {
            const double dx = sxi - px[jb + t], dy = syi - py[jb + t], dz = szi - pz[jb + t];
            d2[t] = dx * dx + dy * dy + dz * dz;
          }
          for (std::uint32_t t = 0; t < m; ++t) {
            const std::uint32_t j = jb + t;
            if (zero_shift && j == i) continue;
            // The pair's own margin replaces the largest one (no change without bounds).
            const double less = pm.e ? pm.margin - std::min(pm.e[i] + pm.e[j], pm.h[i] + pm.h[j]) : 0.0;
            const double wake = wake_r > 0.0 ? wake_r - less : 0.0;
            if (d2[t] <= wake * wake) out.add(j, wa, wb, wc);
            const double contact = radius[i] + radius[j] + skin - less;
            if (j > i && d2[t] <= contact * contact) contacts.push_back({static_cast<std::uint32_t>(i), j});
          }
        }
      }
    }
    out.close_row();
  }
}

}  // namespace

void VerletCellStrategy::build(Particles& p, const Box& box, NeighbourList& list) {
  const std::size_t n = p.size();
  const double L = box.edge;
  for (std::size_t i = 0; i < n; ++i) p.set_position(i, box.wrap(p.position(i)));
  const double r_max = n ? *std::max_element(p.radius.begin(), p.radius.end()) : 0.0;
  // The motion margin widens the reach: the averaged integrator's relative oscillation within a
  // period is not seen by the rebuild test (zero for the resolved schemes).
  built_margin_m_ = margin_m_;
  const double reach = params_.skin_m + margin_m_;
  const double wake_r = params_.cutoff_m > 0.0 ? params_.cutoff_m + reach : 0.0;
  const double search_r = std::max(wake_r, 2.0 * r_max + reach);

  // Cells about half the search radius wide, and not more cells than particles.
  Grid g;
  const int cap = std::max(1, static_cast<int>(std::cbrt(static_cast<double>(n))));
  g.n = static_cast<int>(std::clamp(std::floor(2.0 * L / search_r), 1.0, static_cast<double>(cap)));  // no int overflow
  g.cell = L / g.n;
  g.reach = static_cast<int>(std::ceil(search_r / g.cell));
  g.max_image = std::max(-floor_div(-g.reach, g.n), floor_div(g.n - 1 + g.reach, g.n));

  // Sort the particles by cell (stable), so that a cell is a range of indices.
  cell_of_.resize(n);
  cell_start_.assign(static_cast<std::size_t>(g.n) * g.n * g.n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    cell_of_[i] = static_cast<std::uint32_t>(g.index(g.coord(p.x[i]), g.coord(p.y[i]), g.coord(p.z[i])));
  for (std::size_t i = 0; i < n; ++i) ++cell_start_[cell_of_[i] + 1];
  std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
  order_.resize(n);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::uint32_t i = 0; i < n; ++i) order_[fill[cell_of_[i]]++] = i;
  }
  p.permute(order_);
  g.start = cell_start_.data();
  if (rank_of_) {
    owner_.resize(n);
    for (std::size_t i = 0; i < n; ++i) owner_[i] = rank_of_(p.position(i));
  }
  const int* owner = rank_of_ ? owner_.data() : nullptr;
  PairMargins pm;
  if (bounds_ && margin_m_ > 0.0) {
    bound_e_.resize(n); bound_h_.resize(n);
    for (std::size_t i = 0; i < n; ++i) std::tie(bound_e_[i], bound_h_[i]) = bounds_(p.radius[i], p.density[i]);
    pm = {bound_e_.data(), bound_h_.data(), margin_m_};
  }

  // Rows in chunks of kRows per thread, built in parallel into small per-thread lists and
  // appended in order: the list does not depend on the number of threads, and the build needs no
  // second copy of it. The reserve is virtual memory: only the pages written become resident.
  constexpr std::size_t kRows = 1024;
  const int threads = n >= 256 ? omp_get_max_threads() : 1;
  blocks_.resize(static_cast<std::size_t>(threads));
  block_contacts_.resize(static_cast<std::size_t>(threads));
  list.clear(L, g.max_image, n);  // throws here, not in the threads, when it cannot pack them
  const double expected = static_cast<double>(n) * static_cast<double>(n) / (L * L * L) * (4.0 / 3.0) * std::numbers::pi *
                          wake_r * wake_r * wake_r;  // entries of a uniform sample
  list.reserve(static_cast<std::size_t>(std::min(1.5 * expected, 0.5 * static_cast<double>(UINT32_MAX))));
  contacts_.clear();
  for (std::size_t c0 = 0; c0 < n; c0 += kRows * static_cast<std::size_t>(threads)) {
#pragma omp parallel for num_threads(threads) schedule(static, 1)
    for (int t = 0; t < threads; ++t) {
      const std::size_t i0 = std::min(n, c0 + kRows * static_cast<std::size_t>(t)), i1 = std::min(n, i0 + kRows);
      block_contacts_[t].clear();
      build_rows(p, box, g, wake_r, search_r, reach, pm, i0, i1, owner, rank_, blocks_[t], block_contacts_[t]);
    }
    for (int t = 0; t < threads; ++t) {
      list.append_rows(blocks_[t]);
      contacts_.insert(contacts_.end(), block_contacts_[t].begin(), block_contacts_[t].end());
    }
  }
  list.finish();
  std::sort(contacts_.begin(), contacts_.end(), [](const ContactPair& a, const ContactPair& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  contacts_.erase(std::unique(contacts_.begin(), contacts_.end()), contacts_.end());

  ref_x_ = p.x; ref_y_ = p.y; ref_z_ = p.z; ref_r_ = p.radius;
  built_ = true;
}

namespace {
// The rebuild test's parts over some particles. The displacement sums are in fixed point
// (2^-50 m, truncated), so that their total, and the mean, do not depend on how the particles
// are split among processes.
__extension__ typedef __int128 Int128;  // GCC and Clang: sums of up to 2^64 fixed-point values
struct RebuildParts {
  Int128 sum[3] = {0, 0, 0};
  double top1 = 0.0, top2 = 0.0;  // the two largest takes of the skin [m] (needs_rebuild)
};
constexpr double kFixed = 0x1p50;  // fixed-point units per metre

void add_top(double d, double& top1, double& top2) {
  if (d > top1) { top2 = top1; top1 = d; } else if (d > top2) { top2 = d; }
}

template <class T>
std::vector<T> gather_all(const VerletCellStrategy::Gather& gather, const T& mine) {
  std::vector<char> bytes(sizeof(T));
  std::memcpy(bytes.data(), &mine, sizeof(T));
  const std::vector<char> all = gather(bytes);
  std::vector<T> out(all.size() / sizeof(T));
  std::memcpy(out.data(), all.data(), out.size() * sizeof(T));
  return out;
}
}  // namespace

Vec3 VerletCellStrategy::mean_displacement(const Particles& p, bool every_particle_here) const {
  const std::size_t n = p.size();
  // Under MPI (with a gather) each process sums its own particles; the parts combine exactly.
  const bool split = !every_particle_here && gather_ && owner_.size() == n;
  RebuildParts part;
  for (std::size_t i = 0; i < n; ++i) {
    if (split && owner_[i] != rank_) continue;
    part.sum[0] += static_cast<std::int64_t>((p.x[i] - ref_x_[i]) * kFixed);
    part.sum[1] += static_cast<std::int64_t>((p.y[i] - ref_y_[i]) * kFixed);
    part.sum[2] += static_cast<std::int64_t>((p.z[i] - ref_z_[i]) * kFixed);
  }
  Int128 total[3] = {part.sum[0], part.sum[1], part.sum[2]};
  if (split) {
    total[0] = total[1] = total[2] = 0;
    for (const RebuildParts& r : gather_all(gather_, part))
      for (int k = 0; k < 3; ++k) total[k] += r.sum[k];
  }
  const auto mean = [&](int k) { return static_cast<double>(total[k]) / kFixed / static_cast<double>(n); };
  return {mean(0), mean(1), mean(2)};
}

double VerletCellStrategy::take(const Particles& p, std::size_t i, const Vec3& mean) const {
  const double dx = p.x[i] - ref_x_[i] - mean.x, dy = p.y[i] - ref_y_[i] - mean.y, dz = p.z[i] - ref_z_[i] - mean.z;
  // Its displacement, its radius growth (contact distances grow by R_i' - R_i + R_j' - R_j) and,
  // averaged integrator, the growth of its oscillation bounds (a pair margin
  // min(e_i + e_j, h_i + h_j) grows by at most max(de_i, dh_i) + max(de_j, dh_j)): a merged
  // particle oscillates with its new size.
  double t = std::sqrt(dx * dx + dy * dy + dz * dz) + std::max(0.0, p.radius[i] - ref_r_[i]);
  if (bounds_ && built_margin_m_ > 0.0 && p.radius[i] != ref_r_[i]) {
    const auto [e0, h0] = bounds_(ref_r_[i], p.density[i]);
    const auto [e1, h1] = bounds_(p.radius[i], p.density[i]);
    t += std::max({0.0, e1 - e0, h1 - h0});
  }
  return t;
}

bool VerletCellStrategy::needs_rebuild(const Particles& p) const {
  const std::size_t n = p.size();
  if (n == 0) return false;
  const bool split = gather_ && owner_.size() == n;
  const Vec3 mean = mean_displacement(p, false);
  RebuildParts part;
  for (std::size_t i = 0; i < n; ++i)
    if (!split || owner_[i] == rank_) add_top(take(p, i, mean), part.top1, part.top2);
  double top1 = part.top1, top2 = part.top2;
  if (split) {  // maxima combine exactly
    top1 = top2 = 0.0;
    for (const RebuildParts& r : gather_all(gather_, part)) {
      add_top(r.top1, top1, top2);
      add_top(r.top2, top1, top2);
    }
  }
  // Every pair keeps its reach while the two largest takes fit in the skin. 5 % of the skin is
  // kept for the motion during the coming step (far more than one step moves at 250 steps per
  // period).
  return top1 + top2 > 0.95 * params_.skin_m || margin_m_ > built_margin_m_;
}

bool VerletCellStrategy::update(Particles& p, const Box& box, NeighbourList& list) {
  if (built_ && list.particles() == p.size() && (!needs_rebuild(p) || renew_fastest(p, box, list))) return false;
  build(p, box, list);
  return true;
}

void VerletCellStrategy::after_merge(Particles& p, const Box& box, NeighbourList& list, const MergeMap& map) {
  // Each merged particle gets renewed rows (verlet_repair.cpp); the remap drops its old entries.
  std::vector<char> renewed;
  if (built_ && ref_x_.size() == map.new_index.size() && list.particles() == map.new_index.size()) {
    renewed.assign(p.size(), 0);
    for (std::size_t k = 0; k < map.new_index.size(); ++k)
      if (map.new_index[k] == UINT32_MAX) renewed[map.survivor[k]] = 1;
  }
  list.remap(map.new_index, renewed);
  auto compact = [&](std::vector<double>& v) {
    std::size_t out = 0;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (map.new_index[i] != UINT32_MAX) v[out++] = v[i];
    v.resize(out);
  };
  compact(ref_x_); compact(ref_y_); compact(ref_z_); compact(ref_r_);
  if (!owner_.empty()) {
    std::size_t out = 0;
    for (std::size_t i = 0; i < owner_.size(); ++i)
      if (map.new_index[i] != UINT32_MAX) owner_[out++] = owner_[i];
    owner_.resize(out);
  }
  // The merged particle inherits the candidates of every particle it absorbed.
  for (ContactPair& c : contacts_) {
    std::uint32_t a = map.survivor[c.i], b = map.survivor[c.j];
    c = {std::min(a, b), std::max(a, b)};
  }
  std::erase_if(contacts_, [](const ContactPair& c) { return c.i == c.j; });
  std::sort(contacts_.begin(), contacts_.end(), [](const ContactPair& a, const ContactPair& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  contacts_.erase(std::unique(contacts_.begin(), contacts_.end()), contacts_.end());
  if (!renewed.empty()) renew(p, box, list, renewed, true, takes(p));
}

void VerletCellStrategy::save(std::ostream& out) const {
  write_value(out, built_);
  write_vector(out, ref_x_); write_vector(out, ref_y_); write_vector(out, ref_z_); write_vector(out, ref_r_);
  write_vector(out, contacts_);
}

void VerletCellStrategy::load(std::istream& in) {
  read_value(in, built_);
  read_vector(in, ref_x_); read_vector(in, ref_y_); read_vector(in, ref_z_); read_vector(in, ref_r_);
  read_vector(in, contacts_);
}

void VerletCellStrategy::set_partition(int rank, std::function<int(const Vec3&)> rank_of, Gather gather) {
  rank_ = rank;
  rank_of_ = std::move(rank_of);
  gather_ = std::move(gather);
}

std::vector<char> VerletCellStrategy::own_rows() {
  if (!rank_of_) return {};
  owner_.resize(ref_x_.size());
  for (std::size_t i = 0; i < owner_.size(); ++i) owner_[i] = rank_of_({ref_x_[i], ref_y_[i], ref_z_[i]});
  std::vector<char> keep(owner_.size());
  for (std::size_t i = 0; i < owner_.size(); ++i) keep[i] = owner_[i] == rank_;
  return keep;
}

void VerletCellStrategy::keep_own_contacts() {
  const std::vector<char> keep = own_rows();
  if (!keep.empty()) std::erase_if(contacts_, [&](const ContactPair& c) { return !keep[c.i]; });
}

}  // namespace sonodem
