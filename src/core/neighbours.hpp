#pragma once
// Neighbour list in compressed-row form, stored as runs. The partners of particle i are the runs
// begin(i) .. end(i)-1; a run is a range of consecutive particle indices j0 .. j0+count-1 that
// share one periodic image shift, so that r_ij = x_i - (x_j + shift). With particles sorted in
// space most partners come in long runs and the wake kernel streams over contiguous memory.
// A particle may appear with several shifts (all images within the cutoff), and i may be its own
// partner at a nonzero shift (MODEL.md section 5). Effects gather over these lists.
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
  std::size_t runs() const { return first_.size(); }
  std::uint64_t entries() const;  // number of (j, shift) partners
  std::uint32_t begin(std::size_t i) const { return start_[i]; }
  std::uint32_t end(std::size_t i) const { return start_[i + 1]; }
  std::uint32_t run_first(std::uint32_t r) const { return first_[r]; }
  std::uint32_t run_count(std::uint32_t r) const { return count_[r]; }
  Vec3 run_shift(std::uint32_t r) const { return {sx_[r], sy_[r], sz_[r]}; }

  template <class Fn>  // fn(std::uint32_t j, const Vec3& shift)
  void for_each_partner(std::size_t i, Fn&& fn) const {
    for (std::uint32_t r = start_[i]; r < start_[i + 1]; ++r) {
      const Vec3 shift = run_shift(r);
      for (std::uint32_t j = first_[r]; j < first_[r] + count_[r]; ++j) fn(j, shift);
    }
  }

  // Filling for builders: rows in order of i; consecutive j with one shift extend a run.
  void clear();
  void add(std::uint32_t j, const Vec3& shift);
  void close_row();
  // Appends the rows of another list (built for the next particles) to this one.
  void append_rows(const NeighbourList& other);
  // After merges: drops removed particles (new_index == UINT32_MAX) and renumbers the rest.
  void remap(const std::vector<std::uint32_t>& new_index);

  void save(std::ostream& out) const;
  void load(std::istream& in);
  friend bool operator==(const NeighbourList&, const NeighbourList&) = default;

 private:
  std::vector<std::uint32_t> start_{0};
  std::vector<std::uint32_t> first_, count_;
  std::vector<double> sx_, sy_, sz_;
};

}  // namespace sonodem
