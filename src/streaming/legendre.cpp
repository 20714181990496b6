#include "streaming/legendre.hpp"

#include <cmath>
#include <numbers>

namespace sonodem::streaming {

void legendre_values(int nmax, double x, std::vector<double>& p, std::vector<double>& dp) {
  p.assign(nmax + 1, 0.0);
  dp.assign(nmax + 1, 0.0);
  p[0] = 1.0;
  if (nmax >= 1) { p[1] = x; dp[1] = 1.0; }
  // Bonnet's recursion and P_n' = n P_{n-1} + x P_{n-1}' (valid at x = +-1 too).
  for (int n = 2; n <= nmax; ++n) {
    p[n] = ((2.0 * n - 1.0) * x * p[n - 1] - (n - 1.0) * p[n - 2]) / n;
    dp[n] = n * p[n - 1] + x * dp[n - 1];
  }
}

GaussLegendre gauss_legendre(int points) {
  GaussLegendre g;
  g.nodes.resize(points);
  g.weights.resize(points);
  std::vector<double> p, dp;
  for (int k = 0; k < points; ++k) {
    // Newton from the Chebyshev-like guess; converges to rounding in a few steps.
    double x = -std::cos(std::numbers::pi * (k + 0.75) / (points + 0.5));
    for (int it = 0; it < 100; ++it) {
      legendre_values(points, x, p, dp);
      const double dx = p[points] / dp[points];
      x -= dx;
      if (std::abs(dx) < 1e-16) break;
    }
    legendre_values(points, x, p, dp);
    g.nodes[k] = x;
    g.weights[k] = 2.0 / ((1.0 - x * x) * dp[points] * dp[points]);
  }
  return g;
}

}  // namespace sonodem::streaming
