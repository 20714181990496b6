#include "core/neighbours.hpp"

#include <cmath>
#include <limits>

#include "core/serialize.hpp"

namespace sonodem {

void NeighbourList::clear() {
  start_.assign(1, 0);
  partner_.clear(); sx_.clear(); sy_.clear(); sz_.clear();
}

void NeighbourList::finish() {
  partner_.resize(start_.back());  // drop an earlier padding
  sx_.resize(start_.back()); sy_.resize(start_.back()); sz_.resize(start_.back());
  for (std::uint32_t k = 0; k < kPadding; ++k) add(0, {});
}

void NeighbourList::append_rows(const NeighbourList& other) {
  const auto offset = start_.back();
  const auto used = static_cast<std::ptrdiff_t>(other.start_.back());  // without its padding
  partner_.resize(offset); sx_.resize(offset); sy_.resize(offset); sz_.resize(offset);
  for (std::size_t i = 1; i < other.start_.size(); ++i) start_.push_back(other.start_[i] + offset);
  partner_.insert(partner_.end(), other.partner_.begin(), other.partner_.begin() + used);
  sx_.insert(sx_.end(), other.sx_.begin(), other.sx_.begin() + used);
  sy_.insert(sy_.end(), other.sy_.begin(), other.sy_.begin() + used);
  sz_.insert(sz_.end(), other.sz_.begin(), other.sz_.begin() + used);
}

void NeighbourList::remap(const std::vector<std::uint32_t>& new_index) {
  constexpr auto gone = std::numeric_limits<std::uint32_t>::max();
  std::size_t out = 0;
  std::vector<std::uint32_t> start{0};
  for (std::size_t i = 0; i + 1 < start_.size(); ++i) {
    if (new_index[i] == gone) continue;
    for (std::uint32_t k = start_[i]; k < start_[i + 1]; ++k) {
      const std::uint32_t j = new_index[partner_[k]];
      if (j == gone) continue;
      partner_[out] = j; sx_[out] = sx_[k]; sy_[out] = sy_[k]; sz_[out] = sz_[k];
      ++out;
    }
    start.push_back(static_cast<std::uint32_t>(out));
  }
  partner_.resize(out); sx_.resize(out); sy_.resize(out); sz_.resize(out);
  start_ = std::move(start);
  finish();
}

void NeighbourList::keep_rows(const std::vector<char>& keep) {
  std::size_t out = 0;
  std::vector<std::uint32_t> start{0};
  for (std::size_t i = 0; i + 1 < start_.size(); ++i) {
    for (std::uint32_t k = start_[i]; k < start_[i + 1] && keep[i]; ++k) {
      partner_[out] = partner_[k]; sx_[out] = sx_[k]; sy_[out] = sy_[k]; sz_[out] = sz_[k];
      ++out;
    }
    start.push_back(static_cast<std::uint32_t>(out));
  }
  partner_.resize(out); sx_.resize(out); sy_.resize(out); sz_.resize(out);
  start_ = std::move(start);
  finish();
}

void NeighbourList::build_all_pairs(std::size_t n) {
  clear();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j)
      if (j != i) add(static_cast<std::uint32_t>(j), {});
    close_row();
  }
  finish();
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
  finish();
}

void NeighbourList::save(std::ostream& out) const {
  write_vector(out, start_); write_vector(out, partner_);
  write_vector(out, sx_); write_vector(out, sy_); write_vector(out, sz_);
}

void NeighbourList::load(std::istream& in) {
  read_vector(in, start_); read_vector(in, partner_);
  read_vector(in, sx_); read_vector(in, sy_); read_vector(in, sz_);
}

}  // namespace sonodem
