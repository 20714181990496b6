#pragma once
// Summary statistics of relative deviations, as the paper's Eq. 25.
#include <vector>

namespace sonodem {

struct DeviationStats {
  std::size_t count = 0;
  double mean = 0.0;      // signed mean of the relative deviations [-]
  double sd = 0.0;        // population standard deviation [-]
  double mean_abs = 0.0;  // mean absolute relative deviation [-]
};

DeviationStats deviation_stats(const std::vector<double>& relative_deviations);

}  // namespace sonodem
