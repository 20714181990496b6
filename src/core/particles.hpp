#pragma once
// Particle storage as a structure of arrays: each property is one contiguous vector, so that
// force kernels stream over what they use and the compiler can vectorise them.
#include <cstdint>
#include <vector>

#include "core/vec3.hpp"

namespace sonodem {

struct Particles {
  std::vector<double> x, y, z;     // position [m]
  // Integrated velocity [m/s]: the particle velocity in "dynamic" entrainment, the deviation v'
  // from the imposed oscillation q_p u_ac in "prescribed" entrainment (docs/model.md section 4).
  std::vector<double> vx, vy, vz;
  std::vector<double> radius;      // R [m]
  std::vector<double> density;     // rho_p [kg/m^3]
  std::vector<std::int64_t> id;    // persistent id; a merged particle keeps its cluster's lowest

  std::size_t size() const { return x.size(); }
  bool empty() const { return x.empty(); }
  void reserve(std::size_t n);
  void push_back(const Vec3& pos, const Vec3& vel, double radius_m, double density_kg_m3, std::int64_t pid);

  Vec3 position(std::size_t i) const { return {x[i], y[i], z[i]}; }
  Vec3 velocity(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }
  void set_position(std::size_t i, const Vec3& p) { x[i] = p.x; y[i] = p.y; z[i] = p.z; }
  void set_velocity(std::size_t i, const Vec3& v) { vx[i] = v.x; vy[i] = v.y; vz[i] = v.z; }
  double volume(std::size_t i) const;  // [m^3]
  double mass(std::size_t i) const;    // [kg]

  // Removes the particles whose flag is set, keeping the order of the others.
  void remove_flagged(const std::vector<char>& flagged);
  // Reorders all arrays: new index k holds old index order[k].
  void permute(const std::vector<std::uint32_t>& order);
};

}  // namespace sonodem
