#include "emaphm/prognostics/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "emaphm/core/error.h"

namespace emaphm::prognostics {
namespace {

// A prediction at t whose RUL is uniform on [lo, hi] (quantile k = lo + (hi - lo) k / 100).
RulPrediction Uniform(double t, double lo, double hi) {
  RulPrediction p;
  p.time = t;
  for (int k = 0; k < kQuantileCount; ++k) p.quantiles[k] = lo + (hi - lo) * k / 100.0;
  return p;
}

// The example: at t = 900 a prediction of the event at 950 for a true event at 1000.
// On RUL (Saxena): r* = 100, r = 50, RA = 1 - 50 / 100 = 0.5. On the event time (progpy):
// 1 - |1000 - 950| / 1000 = 0.95, which hides that half the remaining life was lost.
TEST(Metrics, RelativeAccuracyIsOnRul) {
  EXPECT_DOUBLE_EQ(RelativeAccuracy(1000.0 - 900.0, 950.0 - 900.0), 0.5);
  EXPECT_DOUBLE_EQ(RelativeAccuracy(100.0, 150.0), 0.5);
  EXPECT_DOUBLE_EQ(RelativeAccuracy(100.0, 100.0), 1.0);
  EXPECT_DOUBLE_EQ(RelativeAccuracy(100.0, 300.0), -1.0);
}

TEST(Metrics, QuantilesAndProbabilityWithin) {
  // Five samples 1..5: quantile q at position 4q: q = 0.25 -> 2, q = 0.1 -> 1.4, q = 1 -> 5.
  const std::vector<double> s = {1, 2, 3, 4, 5};
  RulPrediction p;
  QuantilesOfSorted(s, &p.quantiles);
  EXPECT_DOUBLE_EQ(p.quantiles[25], 2.0);
  EXPECT_DOUBLE_EQ(p.quantiles[10], 1.4);
  EXPECT_DOUBLE_EQ(p.quantiles[100], 5.0);
  EXPECT_DOUBLE_EQ(p.Median(), 3.0);
  EXPECT_DOUBLE_EQ(p.Quantile(0.125), 1.5);
  // Uniform on [0, 100]: P[20, 50] = 0.3; a point mass at 7: P[6, 8] = P[7, 7] = 1, P[8, 9] = 0.
  const RulPrediction u = Uniform(0.0, 0.0, 100.0);
  EXPECT_NEAR(u.ProbabilityWithin(20.0, 50.0), 0.3, 1e-12);
  EXPECT_NEAR(u.ProbabilityWithin(-10.0, 250.0), 1.0, 1e-12);
  const RulPrediction atom = Uniform(0.0, 7.0, 7.0);
  EXPECT_DOUBLE_EQ(atom.ProbabilityWithin(6.0, 8.0), 1.0);
  EXPECT_DOUBLE_EQ(atom.ProbabilityWithin(7.0, 7.0), 1.0);
  EXPECT_DOUBLE_EQ(atom.ProbabilityWithin(8.0, 9.0), 0.0);
  // Samples that never reach the threshold are +inf and stay so in the quantiles.
  const double inf = std::numeric_limits<double>::infinity();
  // Half of 1000 samples (1..500 s) finite: P[0, 1000] = 0.5 within the grid step 0.01 (0.49).
  std::vector<double> t(1000, inf);
  for (int i = 0; i < 500; ++i) t[i] = i + 1.0;
  QuantilesOfSorted(t, &p.quantiles);
  EXPECT_DOUBLE_EQ(p.quantiles[0], 1.0);
  EXPECT_TRUE(std::isinf(p.Median()));
  EXPECT_NEAR(p.ProbabilityWithin(0.0, 1000.0), 0.5, 0.011);
}

// Convergence of a constant metric M = 1 on [0, 2]: the centroid is (1, 0.5), so
// C = sqrt(1 + 0.25) = 1.1180340 from (t_P, 0) = (0, 0).
TEST(Metrics, ConvergenceOfAConstantIsTheRectangleCentroid) {
  const std::vector<double> t = {0, 1, 2}, m = {1, 1, 1};
  EXPECT_NEAR(Convergence(t, m, 0.0), std::sqrt(1.25), 1e-12);
  const std::vector<double> zero = {0, 0, 0};
  EXPECT_EQ(Convergence(t, zero, 0.0), 0.0);
  EXPECT_TRUE(std::isnan(Convergence(std::vector<double>{1}, std::vector<double>{1}, 0.0)));
}

// x = 1..5, y = (2, 1, 4, 3, 5): sum d^2 = 4, rho = 1 - 6 x 4 / (5 x 24) = 0.8.
// With ties x = (1, 2, 2, 3), y = 1..4: ranks x = (1, 2.5, 2.5, 4); Pearson on the ranks
// = 4.5 / sqrt(4.5 x 5) = 0.9486833.
TEST(Metrics, SpearmanRho) {
  EXPECT_NEAR(SpearmanRho(std::vector<double>{1, 2, 3, 4, 5}, std::vector<double>{2, 1, 4, 3, 5}),
              0.8, 1e-12);
  EXPECT_NEAR(SpearmanRho(std::vector<double>{1, 2, 2, 3}, std::vector<double>{1, 2, 3, 4}),
              0.9486833, 1e-7);
  EXPECT_NEAR(SpearmanRho(std::vector<double>{1, 2, 3}, std::vector<double>{30, 20, 10}), -1.0,
              1e-12);
  EXPECT_TRUE(std::isnan(SpearmanRho(std::vector<double>{1, 1}, std::vector<double>{1, 2})));
}

// Hand-worked trajectory: t_EoL = 1000 s, t_s = 0, alpha = 0.2, beta = 0.5, alpha_PH = 0.1.
//   i  t_i  r*    RUL ~ U[lo, hi]  median  RA                  alpha-lambda bounds, P
//   0    0  1000  [500, 700]       600     1 - 400/1000 = 0.6  [800, 1200]  0      fail
//   1  200   800  [600, 800]       700     1 - 100/800 = 0.875 [640, 960]   0.8    pass
//   2  400   600  [530, 630]       580     1 - 20/600 = 0.96667 [480, 720]  1      pass
//   3  600   400  [350, 450]       400     1                   [320, 480]   1      pass
//   4  800   200  [150, 350]       250     1 - 50/200 = 0.75   [160, 240]   0.4    fail
//   (a prediction at t = 1000 is at the end of life and is ignored)
// lambda -> t_lambda -> first prediction at or after: 0 -> 0 -> i0; 0.1 -> 100 -> i1;
// 0.5 -> 500 -> i3; 0.8 -> 800 -> i4; 0.9 -> 900 -> none.
// PH: bounds r* +- 0.1 x 1000 = r* +- 100; i0 [900, 1100] P = 0; i1 [700, 900] P = 0.5 >= beta
// -> PH = 1000 - 200 = 800 s, 0.8 of life.
// CRA, linear weights t_i / 1000 = (0, .2, .4, .6, .8), sum 2:
//   (0.2 x 0.875 + 0.4 x 0.966667 + 0.6 x 1 + 0.8 x 0.75) / 2 = 1.761667 / 2 = 0.8808333;
//   uniform: (0.6 + 0.875 + 0.966667 + 1 + 0.75) / 5 = 0.8383333.
// Convergence, M = |r* - median| = (400, 100, 20, 0, 50), intervals of 200 s using M_0..M_3:
//   area = 200 x 520 = 104000; x_c = (40000 x 400 + 120000 x 100 + 200000 x 20) / 208000
//   = 32e6 / 208000 = 153.846; y_c = 200 x (160000 + 10000 + 400) / 208000 = 163.846;
//   C = sqrt(153.846^2 + 163.846^2) = 224.7536 s, normalised by 1000 s: 0.2247536.
// Coverage: the 50 % intervals [Q.25, Q.75] of i2..i4 hold r* ([555, 605], [375, 425],
// [200, 300]); i0, i1 do not: 3/5. 90 % ([Q.05, Q.95]): the same three: 3/5.
TEST(Metrics, HandWorkedTrajectory) {
  const std::vector<RulPrediction> p = {Uniform(0, 500, 700),   Uniform(200, 600, 800),
                                        Uniform(400, 530, 630), Uniform(600, 350, 450),
                                        Uniform(800, 150, 350), Uniform(1000, 0, 10)};
  MetricOptions o;
  o.lambdas = {0.0, 0.1, 0.5, 0.8, 0.9};
  const TrajectoryMetrics m = EvaluateTrajectory(p, 1000.0, o);
  EXPECT_EQ(m.predictions, 5);
  EXPECT_EQ(m.first_prediction, 0.0);
  ASSERT_EQ(m.alpha_lambda.size(), 5u);
  const bool pass[5] = {false, true, true, false, false};
  const bool evaluated[5] = {true, true, true, true, false};
  const double used[5] = {0, 200, 600, 800, 0};
  const double ra[5] = {0.6, 0.875, 1.0, 0.75, 0};
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(m.alpha_lambda[k].pass, pass[k]) << k;
    EXPECT_EQ(m.alpha_lambda[k].evaluated, evaluated[k]) << k;
    if (!evaluated[k]) {
      EXPECT_TRUE(std::isnan(m.alpha_lambda[k].relative_accuracy));
      continue;
    }
    EXPECT_EQ(m.alpha_lambda[k].prediction_time, used[k]) << k;
    EXPECT_NEAR(m.alpha_lambda[k].relative_accuracy, ra[k], 1e-12) << k;
  }
  EXPECT_NEAR(m.alpha_lambda[1].probability, 0.8, 1e-12);
  EXPECT_NEAR(m.alpha_lambda[3].probability, 0.4, 1e-12);
  EXPECT_DOUBLE_EQ(m.prognostic_horizon, 800.0);
  EXPECT_DOUBLE_EQ(m.prognostic_horizon_fraction, 0.8);
  EXPECT_NEAR(m.cumulative_relative_accuracy, 0.8808333, 1e-7);
  EXPECT_NEAR(m.convergence_s, 224.7536, 1e-4);
  EXPECT_NEAR(m.convergence, 0.2247536, 1e-7);
  ASSERT_EQ(m.coverage.size(), 2u);
  EXPECT_DOUBLE_EQ(m.coverage[0], 0.6);
  EXPECT_DOUBLE_EQ(m.coverage[1], 0.6);
  o.cra_weighting = CraWeighting::kUniform;
  EXPECT_NEAR(EvaluateTrajectory(p, 1000.0, o).cumulative_relative_accuracy, 0.8383333, 1e-7);
  // Stricter PH bounds (+-5 % of life = +-50 s): i1 [750, 850] holds P = 0.25, i2 [550, 650]
  // holds 0.8 -> PH = 600 s.
  o.horizon_alpha = 0.05;
  EXPECT_DOUBLE_EQ(EvaluateTrajectory(p, 1000.0, o).prognostic_horizon, 600.0);
}

TEST(Metrics, NoPredictionBeforeEndOfLifeIsBadInput) {
  const std::vector<RulPrediction> p = {Uniform(1200, 0, 10)};
  EXPECT_THROW((void)EvaluateTrajectory(p, 1000.0, MetricOptions{}), InputError);
  MetricOptions o;
  std::string err;
  o.lambdas = {0.5, 1.5};
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_NE(err.find("1.5"), std::string::npos);
}

}  // namespace
}  // namespace emaphm::prognostics
