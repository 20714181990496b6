#pragma once
// Legendre polynomials and Gauss-Legendre quadrature for the angular expansion of the streaming
// solver (docs/model.md 5.2). mu = cos(theta), theta measured from the axis e_x.
//
// The stream function is expanded in the Gegenbauer-type functions
//   Q_n(mu) = (1 - mu^2) P_n'(mu),  n = 1 .. N,
// the eigenfunctions of the angular part of E^2:  (1 - mu^2) d^2 Q_n / dmu^2 = -n (n + 1) Q_n.
// They are orthogonal with weight 1/(1 - mu^2):
//   int_{-1}^{1} Q_m Q_n / (1 - mu^2) dmu = delta_mn 2 n (n + 1) / (2 n + 1).
#include <vector>

namespace sonodem::streaming {

struct GaussLegendre {
  std::vector<double> nodes;    // mu_k in (-1, 1), ascending
  std::vector<double> weights;  // w_k, sum = 2
};

// K-point rule, exact for polynomials of degree 2K - 1.
GaussLegendre gauss_legendre(int points);

// P_0 .. P_nmax and their derivatives P_n' at x (each vector has nmax + 1 entries).
void legendre_values(int nmax, double x, std::vector<double>& p, std::vector<double>& dp);

}  // namespace sonodem::streaming
