// The averaged integrator's inline exp(x) - 1 (src/core/fast_expm1.hpp) against glibc's expm1.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/fast_expm1.hpp"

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

}  // namespace
}  // namespace sonodem
