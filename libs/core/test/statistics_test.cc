// The shared scoring statistics against hand-worked values: the Wilson interval, the exact
// Poisson upper bound (chi-square quantiles), and the interpolated quantiles.
#include "emaphm/core/statistics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace emaphm {
namespace {

TEST(Statistics, WilsonIntervalHandWorked) {
  // k = 8, n = 10, z = 1.96: z^2 = 3.8415; denominator 1.38415; center (0.8 + 0.19207) / 1.38415
  // = 0.71681; half 1.96 sqrt(0.016 + 0.0096037) / 1.38415 = 0.22657 -> [0.4902, 0.9433].
  const auto a = WilsonInterval(8, 10);
  EXPECT_NEAR(a[0], 0.4902, 1e-4);
  EXPECT_NEAR(a[1], 0.9433, 1e-4);
  // k = 0: lower 0, upper z^2 / (n + z^2) = 3.8415 / 13.8415 = 0.27753.
  const auto b = WilsonInterval(0, 10);
  EXPECT_DOUBLE_EQ(b[0], 0.0);
  EXPECT_NEAR(b[1], 0.27753, 1e-5);
  const auto c = WilsonInterval(10, 10);
  EXPECT_NEAR(c[0], 1.0 - 0.27753, 1e-5);
  EXPECT_DOUBLE_EQ(c[1], 1.0);
  const auto none = WilsonInterval(0, 0);
  EXPECT_EQ(none[0], 0.0);
  EXPECT_EQ(none[1], 1.0);
}

TEST(Statistics, PoissonUpperBoundIsTheChiSquareQuantile) {
  // P(X <= k; lambda) = 0.05 <=> lambda = chi2_0.95(2k + 2) / 2.
  // k = 0: exp(-lambda) = 0.05 -> -ln 0.05.
  EXPECT_NEAR(PoissonUpperBound(0, 0.95), -std::log(0.05), 1e-9);
  EXPECT_NEAR(PoissonUpperBound(1, 0.95), 9.487729 / 2, 1e-5);   // chi2_0.95(4)
  EXPECT_NEAR(PoissonUpperBound(2, 0.95), 6.295794, 1e-5);       // chi2_0.95(6) = 12.59159
  EXPECT_NEAR(PoissonUpperBound(5, 0.95), 21.02607 / 2, 1e-4);   // chi2_0.95(12)
  // k = 0 at 90 %: -ln 0.1.
  EXPECT_NEAR(PoissonUpperBound(0, 0.90), -std::log(0.1), 1e-9);
  // Many events: chi2_0.95(2002) / 2 by Wilson-Hilferty, 1001 (1 - 1/9009 + 1.644854
  // sqrt(1/9009))^3 = 1053.603 (its error is O(1/df)); the terms exp(-lambda) lambda^i / i!
  // computed by recurrence from exp(-1053) would underflow.
  EXPECT_NEAR(PoissonUpperBound(1000, 0.95), 1053.603, 0.01);
}

TEST(Statistics, Quantiles) {
  EXPECT_DOUBLE_EQ(Quantile({3, 1, 2}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(Quantile({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_NEAR(Quantile({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, 0.9), 9.1, 1e-12);  // 1 + 0.9 * 9
  EXPECT_TRUE(std::isnan(Quantile({}, 0.5)));
}

}  // namespace
}  // namespace emaphm
