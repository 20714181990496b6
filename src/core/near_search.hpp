#pragma once
// The particles near one particle, at their periodic images, for the renewed rows of the Verlet
// list (verlet_repair.cpp, docs/volume.md "Renewed rows"). Positions are those of now, unwrapped
// as they are between builds.
#include <cstdint>
#include <vector>

#include "core/particles.hpp"

namespace sonodem {

struct Near {  // a particle j at image (a, b, c) in box edges, r2 [m^2] from the particle searched
  std::uint32_t j;
  int a, b, c;
  double r2;
};

// Every image of every particle j within `search_r` [m] of particle m (not m itself at zero
// image), in order of j and image. L: the box edge [m] (0: open); images: how many images beyond
// the nearest to try on each side. O(N), in blocks on the threads for large N.
void find_near_all(const Particles& p, std::uint32_t m, double L, int images, double search_r, std::vector<Near>& out);

// The same search through cells of the current wrapped positions, binned once (O(N)): a search
// then reads 27 cells, a few hundred particles in a volume, instead of all N. It applies where
// search_r < L/2, so that only the nearest image of a pair can be within reach (images == 0);
// cells at least search_r wide (1 % to spare for the rounding of the wrap) then hold every
// particle within reach of m in m's cell and the 26 around it, and with at least 3 cells per edge
// those 27 are distinct, so no particle is seen twice. Each candidate's image and r2 come from
// find_near_all's arithmetic and the result is put in its order (by j): the two searches give the
// same vector.
class NearGrid {
 public:
  // False (the caller searches all particles) where the conditions above do not hold. The
  // binning's scratch (cell of each particle, particles by cell) is the caller's, reused.
  bool bin(const Particles& p, double L, int images, double search_r, std::vector<std::uint32_t>& cell_of,
           std::vector<std::uint32_t>& order);
  void find(const Particles& p, std::uint32_t m, double search_r, std::vector<Near>& out) const;

 private:
  int coord(double v) const;  // the cell of a coordinate [m] after the wrap into [0, L)
  int wrap(int a) const { return a < 0 ? a + cells_ : (a >= cells_ ? a - cells_ : a); }
  std::size_t index(int a, int b, int c) const { return (static_cast<std::size_t>(a) * cells_ + b) * cells_ + c; }
  int cells_ = 0;
  double L_ = 0.0, cell_ = 0.0;  // [m]
  std::vector<std::uint32_t> start_;
  const std::uint32_t* order_ = nullptr;
};

}  // namespace sonodem
