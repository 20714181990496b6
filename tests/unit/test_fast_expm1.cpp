// The averaged integrator's inline exp(x) - 1 (src/core/fast_expm1.hpp) against glibc's expm1, and
// the scalar wake's exp(-a) and 1 - exp(-a) from one exponential (physics/wake.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/fast_expm1.hpp"
#include "physics/wake.hpp"

namespace sonodem {
namespace {

TEST(FastExpm1, WithinTwoUlpOfTheLibraryOverTheWholeRange) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> decade(-17.0, 2.0);  // |x| from 1e-17 to 100
  double worst = 0.0;
  for (int i = 0; i < 200000; ++i) {
    const double x = -std::pow(10.0, decade(rng));
    const double want = std::expm1(x);
    worst = std::max(worst, std::fabs(expm1_nonpositive(x) - want) / std::fabs(want));
  }
  EXPECT_LT(worst, 4.5e-16);
}

TEST(FastExpm1, ExactAtTheEnds) {
  EXPECT_EQ(expm1_nonpositive(0.0), 0.0);
  EXPECT_EQ(expm1_nonpositive(-1e-300), -1e-300);  // expm1(x) = x to within rounding
  EXPECT_EQ(expm1_nonpositive(-50.0), -1.0);
  EXPECT_EQ(expm1_nonpositive(-1e6), -1.0);
  EXPECT_TRUE(std::isnan(expm1_nonpositive(std::nan(""))));
  // Near the reduction's break points (x = -(k + 1/2) ln 2) the two sides agree.
  for (int k = 0; k < 60; ++k) {
    const double x = -(k + 0.5) * std::log(2.0);
    for (const double d : {-1e-12, 0.0, 1e-12})
      EXPECT_NEAR(expm1_nonpositive(x + d), std::expm1(x + d), 4.5e-16 * std::fabs(std::expm1(x + d))) << x;
  }
}

TEST(WakeExponential, BothPartsToAFewUlpOnEitherSideOfTheSwitch) {
  // E = exp(-a) and 1 - E for a from 1e-12 to 60, densest around ln 2 where the method changes:
  // each within 4 ulp of glibc's exp and -expm1.
  std::mt19937_64 gen(11);
  std::uniform_real_distribution<double> log_a(std::log(1e-12), std::log(60.0));
  double worst_e = 0.0, worst_1me = 0.0;
  auto check = [&](double a) {
    double e = 0.0, one_minus_e = 0.0;
    exp_and_one_minus(a, e, one_minus_e);
    worst_e = std::max(worst_e, std::fabs(e - std::exp(-a)) / std::exp(-a));
    worst_1me = std::max(worst_1me, std::fabs(one_minus_e + std::expm1(-a)) / -std::expm1(-a));
  };
  for (int k = 0; k < 100000; ++k) check(std::exp(log_a(gen)));
  for (int k = -1000; k <= 1000; ++k) check(std::log(2.0) * (1.0 + 1e-6 * k));
  EXPECT_LT(worst_e, 4.0 * 0x1p-53);
  EXPECT_LT(worst_1me, 4.0 * 0x1p-53);
  double e = 1.0, one_minus_e = 1.0;
  exp_and_one_minus(0.0, e, one_minus_e);
  EXPECT_EQ(e, 1.0);
  EXPECT_EQ(one_minus_e, 0.0);
}

}  // namespace
}  // namespace sonodem
