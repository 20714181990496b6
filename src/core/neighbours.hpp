#pragma once
// Neighbour list in compressed-row form: the partners of particle i are the entries
// start[i] .. start[i+1]-1, each a particle index j and the shift of the periodic image of j
// that is used, so that r_ij = x_i - (x_j + shift). A particle may appear several times with
// different shifts (all images within the cutoff), and i may be its own partner at a nonzero
// shift (MODEL.md section 5). The wake and other pair effects gather over these lists.
#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"

namespace sonodem {

class NeighbourList {
 public:
  // Every j != i, no shift: open boundaries, no cutoff (pair cases and small systems).
  void build_all_pairs(std::size_t n);
  // Every image of every particle within `cutoff` of i, by direct enumeration: O(N^2 images);
  // the reference that faster builders are tested against.
  void build_brute_force(const Particles& p, const Box& box, double cutoff);

  std::size_t particles() const { return start_.empty() ? 0 : start_.size() - 1; }
  std::size_t entries() const { return partner_.size(); }
  std::uint32_t begin(std::size_t i) const { return start_[i]; }
  std::uint32_t end(std::size_t i) const { return start_[i + 1]; }
  const std::uint32_t* partners() const { return partner_.data(); }
  const double* shift_x() const { return sx_.data(); }
  const double* shift_y() const { return sy_.data(); }
  const double* shift_z() const { return sz_.data(); }

  template <class Fn>  // fn(std::uint32_t j, const Vec3& shift)
  void for_each_partner(std::size_t i, Fn&& fn) const {
    for (std::uint32_t k = start_[i]; k < start_[i + 1]; ++k) fn(partner_[k], Vec3{sx_[k], sy_[k], sz_[k]});
  }

  // Low-level filling for builders: rows must be appended in order of i.
  void clear() { start_.assign(1, 0); partner_.clear(); sx_.clear(); sy_.clear(); sz_.clear(); }
  void add(std::uint32_t j, const Vec3& shift) {
    partner_.push_back(j); sx_.push_back(shift.x); sy_.push_back(shift.y); sz_.push_back(shift.z);
  }
  void close_row() { start_.push_back(static_cast<std::uint32_t>(partner_.size())); }

 private:
  std::vector<std::uint32_t> start_{0};
  std::vector<std::uint32_t> partner_;
  std::vector<double> sx_, sy_, sz_;
};

}  // namespace sonodem
