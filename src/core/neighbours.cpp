#include "core/neighbours.hpp"

#include <cmath>

namespace sonodem {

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
            const double r2 = dot(r, r);
            if (r2 > rc2 || (j == i && dot(shift, shift) == 0.0)) continue;  // never i at zero shift
            add(static_cast<std::uint32_t>(j), shift);
          }
    }
    close_row();
  }
}

}  // namespace sonodem
