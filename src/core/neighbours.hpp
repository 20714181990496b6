#pragma once
// Neighbour list in compressed-row form: the partners of particle i are the entries
// begin(i) .. end(i)-1, each a particle index j and the shift of the periodic image of j that is
// used, so that r_ij = x_i - (x_j + shift). A particle may appear several times with different
// shifts (all images within the cutoff), and i may be its own partner at a nonzero shift
// (docs/model.md section 5). Effects gather over these lists; builders sort the particles in space
// so that the partners of i lie close together in memory.
#include <cstdint>
#include <iosfwd>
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

  std::size_t particles() const { return start_.size() - 1; }
  std::uint64_t entries() const { return start_.back(); }
  // Vector kernels may read up to kPadding entries past the end of a row (and mask them off):
  // finish() appends that many harmless entries after the last row.
  static constexpr std::uint32_t kPadding = 8;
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

  // Filling for builders: rows in order of i.
  void clear();
  void add(std::uint32_t j, const Vec3& shift) {
    partner_.push_back(j); sx_.push_back(shift.x); sy_.push_back(shift.y); sz_.push_back(shift.z);
  }
  void close_row() { start_.push_back(static_cast<std::uint32_t>(partner_.size())); }
  // Ends a build: pads past the last row (see kPadding).
  void finish();
  // Appends the rows of another list (built for the next particles) to this one.
  void append_rows(const NeighbourList& other);
  // After merges: drops removed particles (new_index == UINT32_MAX) and renumbers the rest,
  // keeping the order of the remaining entries.
  void remap(const std::vector<std::uint32_t>& new_index);
  // Empties the rows of particles with keep[i] == 0 (another process computes them).
  void keep_rows(const std::vector<char>& keep);

  void save(std::ostream& out) const;
  void load(std::istream& in);
  friend bool operator==(const NeighbourList&, const NeighbourList&) = default;

 private:
  std::vector<std::uint32_t> start_{0};
  std::vector<std::uint32_t> partner_;
  std::vector<double> sx_, sy_, sz_;
};

}  // namespace sonodem
