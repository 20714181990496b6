#include "core/contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "physics/gas.hpp"

namespace sonodem {

// docs/model.md 8: closest approach of the straight relative path d0 -> d1 [m] against R_i + R_j [m].
bool swept_contact(const Vec3& d0, const Vec3& d1, double contact_distance) {
  const Vec3 delta = d1 - d0;
  const double dd = dot(delta, delta);
  double s = dd > 0.0 ? -dot(d0, delta) / dd : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  const Vec3 closest = d0 + s * delta;
  return dot(closest, closest) <= contact_distance * contact_distance;
}

void StepStart::capture(const Particles& p) {
  x = p.x; y = p.y; z = p.z;
}

namespace {

struct PairTester {
  const StepStart& start;
  const Particles& p;
  const Box& box;
  bool operator()(std::uint32_t i, std::uint32_t j) const {
    const Vec3 d0 = box.minimum_image(Vec3{start.x[i] - start.x[j], start.y[i] - start.y[j], start.z[i] - start.z[j]});
    // Unwrapped displacements: positions are not wrapped until after contacts are found.
    const Vec3 move_i{p.x[i] - start.x[i], p.y[i] - start.y[i], p.z[i] - start.z[i]};
    const Vec3 move_j{p.x[j] - start.x[j], p.y[j] - start.y[j], p.z[j] - start.z[j]};
    return swept_contact(d0, d0 + move_i - move_j, p.radius[i] + p.radius[j]);
  }
};

// Cell grid over the end positions with cells at least `reach` wide; calls fn(i, j), i < j, for
// every pair in the same or adjacent cells. Returns false when the box is too small for a grid.
template <class Fn>
bool for_each_close_pair(const Particles& p, const Box& box, double reach, Fn&& fn) {
  if (!box.periodic) return false;
  const std::size_t n = p.size();
  // Cells at least `reach` wide, and not many more cells than particles.
  const int max_cells = std::max(3, static_cast<int>(2.0 * std::cbrt(static_cast<double>(n))));
  const int cells = std::min(max_cells, static_cast<int>(std::floor(box.edge / reach)));
  if (cells < 3) return false;
  const double inv = cells / box.edge;
  std::vector<std::uint32_t> cell_of(n), head(static_cast<std::size_t>(cells) * cells * cells + 1, 0);
  auto index = [&](int a, int b, int c) { return (static_cast<std::size_t>(a) * cells + b) * cells + c; };
  auto coord = [&](double v) {
    const int c = static_cast<int>(std::floor(v * inv)) % cells;
    return c < 0 ? c + cells : c;
  };
  for (std::size_t i = 0; i < n; ++i) cell_of[i] = static_cast<std::uint32_t>(index(coord(p.x[i]), coord(p.y[i]), coord(p.z[i])));
  for (std::size_t i = 0; i < n; ++i) ++head[cell_of[i] + 1];
  std::partial_sum(head.begin(), head.end(), head.begin());
  std::vector<std::uint32_t> sorted(n), fill(head.begin(), head.end() - 1);
  for (std::uint32_t i = 0; i < n; ++i) sorted[fill[cell_of[i]]++] = i;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::size_t ci = cell_of[i];
    const int a = static_cast<int>(ci / (static_cast<std::size_t>(cells) * cells));
    const int b = static_cast<int>((ci / cells) % cells), c = static_cast<int>(ci % cells);
    for (int da = -1; da <= 1; ++da)
      for (int db = -1; db <= 1; ++db)
        for (int dc = -1; dc <= 1; ++dc) {
          const std::size_t cj = index((a + da + cells) % cells, (b + db + cells) % cells, (c + dc + cells) % cells);
          for (std::uint32_t q = head[cj]; q < head[cj + 1]; ++q)
            if (sorted[q] > i) fn(i, sorted[q]);
        }
  }
  return true;
}

template <class Test>
std::vector<ContactPair> collect(const Particles& p, const Box& box, double reach, const Test& test) {
  std::vector<ContactPair> out;
  auto consider = [&](std::uint32_t i, std::uint32_t j) {
    if (test(i, j)) out.push_back({i, j});
  };
  if (!for_each_close_pair(p, box, reach, consider)) {
    const auto n = static_cast<std::uint32_t>(p.size());
    for (std::uint32_t i = 0; i < n; ++i)
      for (std::uint32_t j = i + 1; j < n; ++j) consider(i, j);
  }
  std::sort(out.begin(), out.end(), [](const ContactPair& a, const ContactPair& b) {
    return a.i != b.i ? a.i < b.i : a.j < b.j;
  });
  return out;
}

double max_radius(const Particles& p) {
  return p.empty() ? 0.0 : *std::max_element(p.radius.begin(), p.radius.end());
}

}  // namespace

std::vector<ContactPair> find_swept_contacts(const StepStart& start, const Particles& p, const Box& box,
                                             const std::vector<ContactPair>* candidates) {
  if (candidates) {
    std::vector<ContactPair> out;
    const PairTester test{start, p, box};
    for (const ContactPair& c : *candidates)
      if (test(c.i, c.j)) out.push_back(c);
    return out;  // candidates are sorted
  }
  if (!box.periodic) {  // open boxes: all pairs (pair cases and small systems)
    std::vector<ContactPair> out;
    const PairTester test{start, p, box};
    const auto n = static_cast<std::uint32_t>(p.size());
    for (std::uint32_t i = 0; i < n; ++i)
      for (std::uint32_t j = i + 1; j < n; ++j)
        if (test(i, j)) out.push_back({i, j});
    return out;
  }
  // Only displacement relative to the common motion can bring a pair together.
  const std::size_t n = p.size();
  Vec3 mean;
  for (std::size_t i = 0; i < n; ++i) mean += Vec3{p.x[i] - start.x[i], p.y[i] - start.y[i], p.z[i] - start.z[i]};
  if (n > 0) mean = mean / static_cast<double>(n);
  double max_dev = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    max_dev = std::max(max_dev, norm(Vec3{p.x[i] - start.x[i], p.y[i] - start.y[i], p.z[i] - start.z[i]} - mean));
  // The grid bins end positions, which may lie outside the box: coord() wraps them.
  const double reach = 2.0 * max_radius(p) + 2.0 * max_dev;
  return collect(p, box, reach, PairTester{start, p, box});
}

std::vector<ContactPair> find_overlaps(const Particles& p, const Box& box, const std::vector<ContactPair>* candidates) {
  auto test = [&](std::uint32_t i, std::uint32_t j) {
    const Vec3 d = box.minimum_image(p.position(i) - p.position(j));
    const double s = p.radius[i] + p.radius[j];
    return dot(d, d) <= s * s;
  };
  if (candidates) {
    std::vector<ContactPair> out;
    for (const ContactPair& c : *candidates)
      if (test(c.i, c.j)) out.push_back(c);
    return out;
  }
  return collect(p, box, 2.0 * max_radius(p), test);
}

namespace {
std::uint32_t find_root(std::vector<std::uint32_t>& parent, std::uint32_t a) {
  while (parent[a] != a) a = parent[a] = parent[parent[a]];
  return a;
}
}  // namespace

// docs/model.md 8: each cluster becomes one sphere, m and V summed, R = (3V/4pi)^(1/3) [m], centre of
// mass over minimum-image vectors, velocity = momentum / mass [m/s], lowest persistent id kept.
std::vector<MergeEvent> merge_clusters(Particles& p, const Box& box, const std::vector<ContactPair>& pairs,
                                       MergeMap* map) {
  const std::size_t n = p.size();
  std::vector<std::uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  for (const auto& c : pairs) {
    const std::uint32_t a = find_root(parent, c.i), b = find_root(parent, c.j);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);  // root = lowest index of the cluster
  }
  // Members of each cluster in ascending index order.
  std::vector<std::vector<std::uint32_t>> members(n);
  for (std::uint32_t i = 0; i < n; ++i) members[find_root(parent, i)].push_back(i);

  std::vector<MergeEvent> events;
  std::vector<char> absorbed(n, 0);
  for (std::uint32_t root = 0; root < n; ++root) {
    const auto& m = members[root];
    if (m.size() < 2) continue;
    const Vec3 ref = p.position(root);
    double mass = 0.0, volume = 0.0;
    Vec3 moment, momentum;  // sum m (x - ref) [kg m], sum m v [kg m/s]
    MergeEvent ev{std::numeric_limits<std::int64_t>::max(), {}, 0.0, {}};
    for (std::uint32_t k : m) {
      const double mk = p.mass(k);
      mass += mk;
      volume += p.volume(k);
      moment += mk * box.minimum_image(p.position(k) - ref);
      momentum += mk * p.velocity(k);
      ev.kept_id = std::min(ev.kept_id, p.id[k]);
      ev.member_ids.push_back(p.id[k]);
      if (k != root) absorbed[k] = 1;
    }
    std::sort(ev.member_ids.begin(), ev.member_ids.end());
    ev.radius = std::cbrt(3.0 * volume / (4.0 * kPi));
    // The stored position stays unwrapped, next to the cluster, so that neighbour-list image
    // shifts stay valid; wrapping happens when the list is rebuilt (the event reports it wrapped).
    const Vec3 centre = ref + moment / mass;
    ev.position = box.wrap(centre);
    p.set_position(root, centre);
    p.set_velocity(root, momentum / mass);
    p.radius[root] = ev.radius;
    p.density[root] = mass / sphere_volume(ev.radius);  // m / V, with V from the merged radius
    p.id[root] = ev.kept_id;
    events.push_back(std::move(ev));
  }
  if (map) {
    map->new_index.assign(n, std::numeric_limits<std::uint32_t>::max());
    std::uint32_t next = 0;
    for (std::uint32_t i = 0; i < n; ++i)
      if (!absorbed[i]) map->new_index[i] = next++;
    map->survivor.resize(n);
    for (std::uint32_t i = 0; i < n; ++i) map->survivor[i] = map->new_index[find_root(parent, i)];
  }
  if (!events.empty()) p.remove_flagged(absorbed);
  return events;
}

}  // namespace sonodem
