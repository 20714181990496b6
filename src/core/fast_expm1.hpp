#pragma once
// exp(x) - 1 for x <= 0, inline: the averaged integrator's relaxation factor 1 - exp(-beta h),
// evaluated once per particle, sub-step and pass (docs/averaged.md 2), where each sub-step waits on
// the one before: glibc's expm1 took 11 % of a 10^5-particle run at Q = 8 (perf), with 21 ns of
// dependent latency against 14 ns for this one (docs/averaged.md 6).
// Method: x = n ln 2 + r with |r| <= ln 2 / 2 (Cody-Waite), expm1(r) from its Taylor series to
// r^14 (Estrin's scheme), then expm1(x) = 2^n expm1(r) + (2^n - 1), exact in the last step for
// n <= 0. Relative error within 4.5e-16 of std::expm1 over the whole range (test FastExpm1.*),
// exact 0 at 0.
// Only for x <= 0 (a rate times a time step).
#include <cmath>
#include <cstdint>
#include <cstring>

namespace sonodem {

namespace detail {
// 1 / k! for k = 2 .. 14.
constexpr double inverse_factorial(int k) { return k <= 1 ? 1.0 : inverse_factorial(k - 1) / k; }
}  // namespace detail

inline double expm1_nonpositive(double x) {
  // Below -42 exp(x) < 6e-19, less than half an ulp of 1: the result rounds to -1. A NaN passes
  // through (the conversion of n below would not be defined for it).
  if (!(x >= -42.0)) return std::isnan(x) ? x : -1.0;
  constexpr double kLog2e = 1.4426950408889634, kLn2Hi = 0.6931471803691238, kLn2Lo = 1.9082149292705877e-10;
  const double n = std::nearbyint(x * kLog2e);
  const double r = (x - n * kLn2Hi) - n * kLn2Lo;
  // expm1(r) = r + r^2 q(r), q = sum over k = 2 .. 14 of r^(k-2) / k!, by Estrin's scheme: the
  // pairs, then pairs of pairs, so that the chain of dependent multiply-adds is 4 long, not 13
  // (the integrator's sub-steps wait on this result).
  constexpr auto c = [](int k) { return detail::inverse_factorial(k); };
  const double r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const double p0 = c(2) + c(3) * r, p1 = c(4) + c(5) * r, p2 = c(6) + c(7) * r, p3 = c(8) + c(9) * r;
  const double p4 = c(10) + c(11) * r, p5 = c(12) + c(13) * r, p6 = c(14);
  const double s0 = p0 + p1 * r2, s1 = p2 + p3 * r2, s2 = p4 + p5 * r2;
  const double q = (s0 + s1 * r4) + (s2 + p6 * r4) * r8;
  const double e = r + r * r * q;
  if (n == 0.0) return e;
  // 2^n from its bits (n in [-61, 0]: a normal number), exact; so is 2^n - 1.
  const std::uint64_t bits = static_cast<std::uint64_t>(static_cast<std::int64_t>(n) + 1023) << 52;
  double t;
  std::memcpy(&t, &bits, sizeof t);
  return t * e + (t - 1.0);
}

}  // namespace sonodem
