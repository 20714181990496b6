#include "core/neighbours.hpp"

#include <cmath>
#include <limits>

#include "core/serialize.hpp"

namespace sonodem {

void NeighbourList::clear() {
  start_.assign(1, 0);
  first_.clear(); count_.clear(); sx_.clear(); sy_.clear(); sz_.clear();
}

void NeighbourList::add(std::uint32_t j, const Vec3& shift) {
  const std::size_t r = first_.size();
  if (r > start_.back() && first_[r - 1] + count_[r - 1] == j && sx_[r - 1] == shift.x && sy_[r - 1] == shift.y &&
      sz_[r - 1] == shift.z) {
    ++count_[r - 1];
    return;
  }
  first_.push_back(j); count_.push_back(1);
  sx_.push_back(shift.x); sy_.push_back(shift.y); sz_.push_back(shift.z);
}

void NeighbourList::close_row() { start_.push_back(static_cast<std::uint32_t>(first_.size())); }

std::uint64_t NeighbourList::entries() const {
  std::uint64_t n = 0;
  for (std::uint32_t c : count_) n += c;
  return n;
}

void NeighbourList::append_rows(const NeighbourList& other) {
  const auto offset = static_cast<std::uint32_t>(first_.size());
  for (std::size_t i = 1; i < other.start_.size(); ++i) start_.push_back(other.start_[i] + offset);
  first_.insert(first_.end(), other.first_.begin(), other.first_.end());
  count_.insert(count_.end(), other.count_.begin(), other.count_.end());
  sx_.insert(sx_.end(), other.sx_.begin(), other.sx_.end());
  sy_.insert(sy_.end(), other.sy_.begin(), other.sy_.end());
  sz_.insert(sz_.end(), other.sz_.begin(), other.sz_.end());
}

void NeighbourList::remap(const std::vector<std::uint32_t>& new_index) {
  constexpr auto gone = std::numeric_limits<std::uint32_t>::max();
  NeighbourList out;
  for (std::size_t i = 0; i + 1 < start_.size(); ++i) {
    if (new_index[i] == gone) continue;
    for (std::uint32_t r = start_[i]; r < start_[i + 1]; ++r) {
      // Compaction keeps order, so the survivors of a run stay consecutive.
      std::uint32_t first = gone, count = 0;
      for (std::uint32_t j = first_[r]; j < first_[r] + count_[r]; ++j)
        if (new_index[j] != gone) {
          if (first == gone) first = new_index[j];
          ++count;
        }
      if (count == 0) continue;
      out.first_.push_back(first); out.count_.push_back(count);
      out.sx_.push_back(sx_[r]); out.sy_.push_back(sy_[r]); out.sz_.push_back(sz_[r]);
    }
    out.close_row();
  }
  *this = std::move(out);
}

void NeighbourList::build_all_pairs(std::size_t n) {
  clear();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) add(static_cast<std::uint32_t>(j), {});
    close_row();
  }
}

void NeighbourList::build_brute_force(const Particles& p, const Box& box, double cutoff) {
  clear();
  const std::size_t n = p.size();
  const int reach = box.periodic ? static_cast<int>(std::ceil(cutoff / box.edge)) + 1 : 0;
  const double rc2 = cutoff * cutoff;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      // Base image: the minimum image of j relative to i; others are whole box shifts of it.
      const Vec3 d = p.position(i) - p.position(j);
      const Vec3 base = box.periodic ? d - box.minimum_image(d) : Vec3{};
      for (int a = -reach; a <= reach; ++a)
        for (int b = -reach; b <= reach; ++b)
          for (int c = -reach; c <= reach; ++c) {
            const Vec3 shift = base + Vec3{a * box.edge, b * box.edge, c * box.edge};
            const Vec3 r = d - shift;
            if (dot(r, r) > rc2 || (j == i && dot(shift, shift) == 0.0)) continue;  // never i at zero shift
            add(static_cast<std::uint32_t>(j), shift);
          }
    }
    close_row();
  }
}

void NeighbourList::save(std::ostream& out) const {
  write_vector(out, start_); write_vector(out, first_); write_vector(out, count_);
  write_vector(out, sx_); write_vector(out, sy_); write_vector(out, sz_);
}

void NeighbourList::load(std::istream& in) {
  read_vector(in, start_); read_vector(in, first_); read_vector(in, count_);
  read_vector(in, sx_); read_vector(in, sy_); read_vector(in, sz_);
}

}  // namespace sonodem
