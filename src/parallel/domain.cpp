#include "parallel/domain.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sonodem {

std::array<int, 3> brick_dims(int ranks) {
  if (ranks < 1) throw std::invalid_argument(fmt::format("rank count {} must be at least 1", ranks));
  std::array<int, 3> best{ranks, 1, 1};
  double best_surface = 3.0 * ranks;  // halo area per brick volume, up to a constant
  for (int a = 1; a <= ranks; ++a) {
    if (ranks % a) continue;
    for (int b = 1; b <= ranks / a; ++b) {
      if ((ranks / a) % b) continue;
      const int c = ranks / a / b;
      const double surface = static_cast<double>(a) + b + c;  // sum of 1 / brick edge (L = 1)
      if (surface < best_surface - 1e-12) {
        best_surface = surface;
        best = {a, b, c};
      }
    }
  }
  std::sort(best.begin(), best.end(), std::greater<>());
  return best;
}

Domain::Domain(int ranks, double edge_m, std::array<int, 3> dims) : dims_(dims), edge_(edge_m) {
  if (dims_ == std::array<int, 3>{0, 0, 0}) dims_ = brick_dims(ranks);
  if (dims_[0] < 1 || dims_[1] < 1 || dims_[2] < 1 || dims_[0] * dims_[1] * dims_[2] != ranks)
    throw std::invalid_argument(
        fmt::format("bricks {} x {} x {} do not make {} ranks", dims_[0], dims_[1], dims_[2], ranks));
}

int Domain::rank_of(const Vec3& p) const {
  auto coord = [&](double v, int n) { return std::clamp(static_cast<int>(std::floor(v / edge_ * n)), 0, n - 1); };
  return (coord(p.x, dims_[0]) * dims_[1] + coord(p.y, dims_[1])) * dims_[2] + coord(p.z, dims_[2]);
}

std::string Domain::describe() const {
  const Vec3 b = brick();
  return fmt::format("{} x {} x {} bricks of {:.4g} x {:.4g} x {:.4g} um", dims_[0], dims_[1], dims_[2], b.x * 1e6,
                     b.y * 1e6, b.z * 1e6);
}

}  // namespace sonodem
