#pragma once
// The simulation domain: open (pair cases) or a cubic periodic box of edge L (volume cases).
#include <cmath>

#include "core/vec3.hpp"

namespace sonodem {

struct Box {
  bool periodic = false;
  double edge = 0.0;  // L [m], used when periodic

  static Box open() { return {}; }
  static Box cube(double edge_m) { return {true, edge_m}; }

  // Minimum-image separation vector (docs/model.md section 8).
  Vec3 minimum_image(Vec3 d) const {
    if (!periodic) return d;
    d.x -= edge * std::nearbyint(d.x / edge);
    d.y -= edge * std::nearbyint(d.y / edge);
    d.z -= edge * std::nearbyint(d.z / edge);
    return d;
  }
  // Maps a position into [0, L)^3.
  Vec3 wrap(Vec3 p) const {
    if (!periodic) return p;
    p.x -= edge * std::floor(p.x / edge);
    p.y -= edge * std::floor(p.y / edge);
    p.z -= edge * std::floor(p.z / edge);
    // floor of a tiny negative quotient can land exactly on L: keep the half-open interval.
    if (p.x >= edge) p.x -= edge;
    if (p.y >= edge) p.y -= edge;
    if (p.z >= edge) p.z -= edge;
    return p;
  }
};

}  // namespace sonodem
