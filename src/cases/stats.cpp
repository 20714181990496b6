#include "cases/stats.hpp"

#include <cmath>

namespace sonodem {

DeviationStats deviation_stats(const std::vector<double>& d) {
  DeviationStats s;
  s.count = d.size();
  if (d.empty()) return s;
  for (double x : d) { s.mean += x; s.mean_abs += std::abs(x); }
  s.mean /= static_cast<double>(d.size());
  s.mean_abs /= static_cast<double>(d.size());
  for (double x : d) s.sd += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(s.sd / static_cast<double>(d.size()));
  return s;
}

}  // namespace sonodem
