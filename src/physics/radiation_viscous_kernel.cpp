#include "physics/radiation_viscous_kernel.hpp"

#include <bit>
#include <cmath>

#include "core/neighbours.hpp"
#include "core/vec3.hpp"

namespace sonodem {

namespace {
// cos and sin of x >= 0 in one range reduction, branch-free so that the row loop vectorises
// (libmvec's two vector cos calls cost a third of the kernel). x = n pi/2 + t, |t| <= pi/4,
// Taylor polynomials to t^16 and t^15 (truncation below 1e-16); the reduction in two parts of
// pi/2 keeps t accurate to about n ulp, plenty for rho = r/delta below 1e4.
inline void cos_sin(double x, double& c, double& s) {
  const double n = std::nearbyint(x * (2.0 / kPi));
  const double t = (x - n * 1.5707963267948966) - n * 6.123233995736766e-17;
  const double t2 = t * t;
  const double sp = t * (1.0 + t2 * (-1.0 / 6 + t2 * (1.0 / 120 + t2 * (-1.0 / 5040 + t2 * (1.0 / 362880 +
                    t2 * (-1.0 / 39916800 + t2 * (1.0 / 6227020800 + t2 * (-1.0 / 1307674368000))))))));
  const double cp = 1.0 + t2 * (-0.5 + t2 * (1.0 / 24 + t2 * (-1.0 / 720 + t2 * (1.0 / 40320 + t2 * (-1.0 / 3628800 +
                    t2 * (1.0 / 479001600 + t2 * (-1.0 / 87178291200 + t2 * (1.0 / 20922789888000))))))));
  const auto q = static_cast<std::int64_t>(n) & 3;
  const double cs = (q & 1) ? sp : cp, sn = (q & 1) ? cp : sp;  // quadrants 1 and 3 swap
  c = ((q + 1) & 2) ? -cs : cs;                                   // cos < 0 in quadrants 1, 2
  s = (q & 2) ? -sn : sn;                                         // sin < 0 in quadrants 2, 3
}

// exp(-x) for x >= 0, branch-free: 2^-k p(f), x = k ln 2 - f, |f| <= ln2/2, Taylor to f^13
// (truncation below 1e-17); the argument is clamped at 700, where the result is below 1e-304.
inline double exp_neg(double x) {
  const double y = -std::fmin(x, 700.0);
  const double k = std::nearbyint(y * 1.4426950408889634);
  const double f = (y - k * 0.6931471805599453) - k * 2.3190468138462996e-17;
  double p = 1.0 / 6227020800.0;
  for (double c : {1.0 / 479001600, 1.0 / 39916800, 1.0 / 3628800, 1.0 / 362880, 1.0 / 40320, 1.0 / 5040, 1.0 / 720,
                   1.0 / 120, 1.0 / 24, 1.0 / 6, 0.5, 1.0, 1.0})
    p = p * f + c;
  const auto bits = static_cast<std::uint64_t>(static_cast<std::int64_t>(k) + 1023) << 52;
  return p * std::bit_cast<double>(bits);
}
}  // namespace

// docs/model.md 6.1 in real arithmetic, lane by lane. With x = i K r = (-rho, rho), rho = r/delta:
//   h(x) - 1 = E (1 + rho, -rho - 2 rho^2/3) - 1,  q(x) - 1 = E (1 + rho - rho^3/3, -rho - rho^2 - rho^3/3) - 1,
//   E = e^{-rho} (cos rho, sin rho); and with kappa = k_a r < 0.1 the acoustic factors as series:
//   h(i kappa) - 1 = (kappa^2/6 + kappa^4/24 - kappa^6/144 + ..., kappa^5/45 - kappa^7/630 + ...)
//   to kappa^11 (relative truncation error below 1e-12 at kappa = 0.1).
// This file is compiled with -ffast-math for the vector exp and sincos (no infinities arise:
// masked lanes use r = delta: a lane with exp(-1e4) would take libmvec's slow scalar path).
ViscousRowResult viscous_radiation_row(const ViscousRowData& d, std::uint32_t m, std::int64_t kb, std::int64_t ke) {
  const std::uint32_t* __restrict word = d.entries.word;
  const double* __restrict shift_of = d.entries.shift_of;
  const std::uint32_t index_mask = d.entries.index_mask, field_mask = d.entries.field_mask;
  const int at_x = d.entries.image_shift, at_y = at_x + d.entries.image_bits, at_z = at_y + d.entries.image_bits;
  const double *__restrict px = d.px, *__restrict py = d.py, *__restrict pz = d.pz;
  const double *__restrict dre = d.d_re, *__restrict dim = d.d_im;
  const double xm = px[m], ym = py[m], zm = pz[m], dmr = dre[m], dmi = dim[m];
  const double rc2 = d.rc2, near2 = d.near_m * d.near_m, inv_delta = 1.0 / d.delta, ka = d.k_acoustic;
  const double pre = d.prefactor;
  double fx = 0.0, fy = 0.0, fz = 0.0;
  std::uint64_t evaluated = 0, near = 0;
  const std::int64_t kv = NeighbourList::padded_end(kb, ke);
#pragma omp simd reduction(+ : fx, fy, fz, evaluated, near)
  for (std::int64_t q = kb; q < kv; ++q) {
    const std::uint32_t wq = word[q], j = wq & index_mask;
    const double sx = shift_of[(wq >> at_x) & field_mask], sy = shift_of[(wq >> at_y) & field_mask],
                 sz = shift_of[(wq >> at_z) & field_mask];
    const double dx = xm - px[j] - sx, dy = ym - py[j] - sy, dz = zm - pz[j] - sz;
    const double r2 = dx * dx + dy * dy + dz * dz;
    const bool within = q < ke && r2 <= rc2 && r2 > 0.0;
    const bool use = within && r2 >= near2;
    const double rr = use ? std::sqrt(r2) : d.delta;  // masked lanes: rho = 1, no underflow in exp
    const double inv_r = 1.0 / rr;
    const double c = dx * inv_r, c2 = c * c;
    const double rho = rr * inv_delta, rho2 = rho * rho, rho3 = rho2 * rho;
    const double e = exp_neg(rho);
    double cr, sr;
    cos_sin(rho, cr, sr);
    const double er = e * cr, ei = e * sr;
    // h(xv) - 1 and q(xv) - 1
    const double phr = 1.0 + rho, phi = -rho - 2.0 / 3.0 * rho2;
    const double pqr = 1.0 + rho - rho3 / 3.0, pqi = -rho - rho2 - rho3 / 3.0;
    const double hvr = er * phr - ei * phi - 1.0, hvi = er * phi + ei * phr;
    const double qvr = er * pqr - ei * pqi - 1.0, qvi = er * pqi + ei * pqr;
    // h(i kappa) - 1 and (kappa^2/3)(1 - i kappa) e^{i kappa}, series in kappa < 0.1
    const double k1 = ka * rr, k2 = k1 * k1;
    const double har = k2 * (1.0 / 6.0 + k2 * (1.0 / 24.0 - k2 * (1.0 / 144.0 - k2 * (1.0 / 3456.0 - k2 / 172800.0))));
    const double hai = k2 * k2 * k1 * (1.0 / 45.0 - k2 * (1.0 / 630.0 - k2 * (1.0 / 22680.0 - k2 / 1496880.0)));
    const double cs = 1.0 - k2 * (0.5 - k2 * (1.0 / 24.0 - k2 * (1.0 / 720.0 - k2 / 40320.0)));
    const double sn = k1 * (1.0 - k2 * (1.0 / 6.0 - k2 * (1.0 / 120.0 - k2 * (1.0 / 5040.0 - k2 / 362880.0))));
    const double ear = k2 / 3.0 * (cs + k1 * sn), eai = k2 / 3.0 * (sn - k1 * cs);
    // Z = conj(D_m) D_n
    const double zr = dmr * dre[j] + dmi * dim[j], zi = dmr * dim[j] - dmi * dre[j];
    const double w = 3.0 * c2 - 1.0;
    const double radr = w * (har - hvr) - c2 * ear, radi = w * (hai - hvi) - c2 * eai;
    const double a = use ? pre * inv_r * inv_r * inv_r * inv_r : 0.0;
    const double f_r = a * (zr * radr - zi * radi);
    const double p = a * (zr * (har - qvr) - zi * (hai - qvi));
    const double along_r = (f_r + 2.0 * c2 * p) * inv_r;
    fx += along_r * dx - 2.0 * c * p;
    fy += along_r * dy;
    fz += along_r * dz;
    evaluated += use ? 1u : 0u;
    near += within && !use ? 1u : 0u;
  }
  ViscousRowResult out;
  out.f[0] = fx; out.f[1] = fy; out.f[2] = fz;
  out.evaluated = evaluated;
  out.near = near;
  return out;
}

}  // namespace sonodem
