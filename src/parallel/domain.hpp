#pragma once
// Brick decomposition of the periodic box among P ranks (the LAMMPS "Domain"): P = px py pz
// bricks of equal size, chosen as close to cubes as P allows (like MPI_Dims_create) or given.
// A particle belongs to the brick that holds its wrapped position at the last neighbour-list
// build; that rank computes its rows (wake, forces, contact candidates).
#include <array>
#include <string>

#include "core/vec3.hpp"

namespace sonodem {

class Domain {
 public:
  // dims all zero: chosen from the rank count; otherwise px * py * pz must equal ranks.
  Domain(int ranks, double edge_m, std::array<int, 3> dims = {0, 0, 0});

  int ranks() const { return dims_[0] * dims_[1] * dims_[2]; }
  const std::array<int, 3>& dims() const { return dims_; }
  double edge() const { return edge_; }  // L [m]
  // Rank of the brick that holds the wrapped position p [m] (ranks in x-major order).
  int rank_of(const Vec3& p) const;
  // The edges of one brick [m].
  Vec3 brick() const { return {edge_ / dims_[0], edge_ / dims_[1], edge_ / dims_[2]}; }
  std::string describe() const;  // "2 x 1 x 1 bricks of 40 x 80 x 80 um"

 private:
  std::array<int, 3> dims_;
  double edge_;
};

// The most cubic px >= py >= pz with px py pz = ranks.
std::array<int, 3> brick_dims(int ranks);

}  // namespace sonodem
