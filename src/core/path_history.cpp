#include "core/path_history.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "core/serialize.hpp"

namespace sonodem {

namespace {
// Block i of `a` (width floats) becomes old block src[i] (src[i] < 0: any unused one), in place:
// the map is completed to a permutation with the unused old blocks and applied cycle by cycle,
// so that no second copy of the paths is made (384 bytes per particle at Q = 16).
void gather_blocks(std::vector<float>& a, std::size_t width, std::vector<std::int64_t> src, std::size_t n_old) {
  const std::size_t n = std::max(src.size(), n_old), n_new = src.size();
  a.resize(n * width);
  std::vector<char> used(n, 0);
  for (const std::int64_t s : src)
    if (s >= 0) used[static_cast<std::size_t>(s)] = 1;
  src.resize(n, -1);
  std::size_t spare = 0;
  for (std::int64_t& s : src) {
    if (s >= 0) continue;
    while (used[spare]) ++spare;
    s = static_cast<std::int64_t>(spare);
    used[spare] = 1;
  }
  std::vector<char> done(n, 0);
  std::vector<float> tmp(width);
  auto block = [&](std::size_t k) { return a.begin() + static_cast<std::ptrdiff_t>(k * width); };
  for (std::size_t start = 0; start < n; ++start) {
    if (done[start]) continue;
    done[start] = 1;
    if (static_cast<std::size_t>(src[start]) == start) continue;
    std::copy(block(start), block(start + 1), tmp.begin());
    std::size_t k = start;
    for (;;) {
      const auto next = static_cast<std::size_t>(src[k]);
      if (next == start) {
        std::copy(tmp.begin(), tmp.end(), block(k));
        break;
      }
      std::copy(block(next), block(next + 1), block(k));
      done[next] = 1;
      k = next;
    }
  }
  a.resize(n_new * width);
}
}  // namespace

void PathHistory::keep(const Particles& p, std::vector<float>& paths, std::size_t width) {
  id_ = p.id;
  radius_ = p.radius;
  width_ = width;
  paths_.clear();
  paths_.swap(paths);
  ready_ = true;
}

bool PathHistory::take(const Particles& p, std::size_t width, std::vector<float>& paths, std::vector<char>& matched) {
  if (!ready_ || width != width_) return false;
  const std::size_t n = p.size();
  matched.assign(n, 0);
  if (id_ == p.id) {  // the common case: no merge and no reordering since the step
    for (std::size_t i = 0; i < n; ++i) matched[i] = radius_[i] == p.radius[i];
  } else {
    std::vector<std::pair<std::int64_t, std::size_t>> old(id_.size());  // (id, index), sorted by id
    for (std::size_t k = 0; k < id_.size(); ++k) old[k] = {id_[k], k};
    std::sort(old.begin(), old.end());
    std::vector<std::int64_t> src(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
      const auto it = std::lower_bound(old.begin(), old.end(), std::pair{p.id[i], std::size_t{0}});
      if (it == old.end() || it->first != p.id[i] || radius_[it->second] != p.radius[i]) continue;
      src[i] = static_cast<std::int64_t>(it->second);
      matched[i] = 1;
    }
    gather_blocks(paths_, width_, std::move(src), id_.size());
  }
  paths.swap(paths_);
  paths_.clear();
  ready_ = false;
  return true;
}

void PathHistory::save(std::ostream& out) const {
  write_value(out, static_cast<std::uint8_t>(ready_));
  if (!ready_) return;
  write_value(out, static_cast<std::uint64_t>(width_));
  write_vector(out, id_);
  write_vector(out, radius_);
  write_vector(out, paths_);
}

void PathHistory::load(std::istream& in) {
  std::uint8_t ready = 0;
  read_value(in, ready);
  ready_ = ready != 0;
  if (!ready_) return;
  std::uint64_t width = 0;
  read_value(in, width);
  width_ = width;
  read_vector(in, id_);
  read_vector(in, radius_);
  read_vector(in, paths_);
  if (radius_.size() != id_.size() || paths_.size() != id_.size() * width_)
    throw std::runtime_error("checkpoint: the averaged integrator's path history is corrupt");
}

}  // namespace sonodem
