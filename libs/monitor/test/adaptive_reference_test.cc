// The drift-following healthy reference: the update rule by hand, and on a synthetic stream a
// slow healthy drift that a fixed reference alarms on but the adaptive one does not, followed by
// a step fault that alarms and is never learned.
#include "emaphm/monitor/adaptive_reference.h"

#include <gtest/gtest.h>

#include "emaphm/core/random.h"
#include "emaphm/monitor/detectors.h"

namespace emaphm::monitor {
namespace {

TEST(AdaptiveReference, UpdateRuleByHand) {
  // Two load levels (10 and 20), 6 rows each; level 10: feature values 0..5 -> mean 2.5,
  // sample std sqrt(3.5) = 1.8708.
  Eigen::MatrixXd x(12, 1);
  std::vector<double> load(12, 10.0);
  for (int i = 0; i < 6; ++i) {
    x(i, 0) = i;
    x(6 + i, 0) = 100.0 + 2 * i;
    load[std::size_t(6 + i)] = 20.0;
  }
  AdaptiveReference ref;
  ref.Fit(x, load, {.rate = 0.25, .margin = 0.5, .max_offset = 1.0});
  Eigen::RowVectorXd obs(1);
  obs << 4.5;
  // Healthy with margin: b = 0.25 (4.5 - 2.5 - 0) = 0.5.
  EXPECT_TRUE(ref.Update(obs, 10.0, 0.4));
  EXPECT_NEAR(ref.offset(0)(0), 0.5, 1e-12);
  EXPECT_NEAR(ref.Corrected(obs, 10.0)(0), 4.0, 1e-12);
  // Between the margin and the alarm, or alarmed: not learned.
  EXPECT_FALSE(ref.Update(obs, 10.0, 0.6));
  EXPECT_FALSE(ref.Update(obs, 10.0, 3.0));
  EXPECT_NEAR(ref.offset(0)(0), 0.5, 1e-12);
  // b = 0.5 + 0.25 (4.5 - 2.5 - 0.5) = 0.875; then 0.875 + 0.25 (12.5 - 2.5 - 0.875) = 3.156,
  // clamped to max_offset * s = 1.8708.
  EXPECT_TRUE(ref.Update(obs, 10.0, 0.1));
  EXPECT_NEAR(ref.offset(0)(0), 0.875, 1e-12);
  obs << 12.5;
  EXPECT_TRUE(ref.Update(obs, 10.0, 0.1));
  EXPECT_NEAR(ref.offset(0)(0), std::sqrt(3.5), 1e-12);
  // The other level and an unseen load are untouched.
  EXPECT_EQ(ref.offset(1)(0), 0.0);
  EXPECT_FALSE(ref.Update(obs, 15.0, 0.1));
  EXPECT_EQ(ref.Corrected(obs, 15.0)(0), 12.5);
  ref.Reset();
  EXPECT_EQ(ref.offset(0)(0), 0.0);
}

TEST(AdaptiveReference, FollowsSlowDriftButNotAStepFault) {
  // Two N(0, 1) features, one load level; D^2 with tau = chi2_2(0.99) = 9.2103 (exact for
  // independent unit normals; the fitted shrinkage covariance is within sampling error of I).
  RandomStream rng(7, "adaptive_reference_test");
  Eigen::MatrixXd train(400, 2);
  for (Eigen::Index i = 0; i < train.rows(); ++i) train.row(i) << rng.Normal(), rng.Normal();
  const std::vector<double> load(400, 1.0);
  MahalanobisDetector detector({0, 1}, 0.01);
  detector.Fit(train, load);
  AdaptiveReference adaptive;
  adaptive.Fit(train, load, {.rate = 0.1, .margin = 0.5, .max_offset = 3.0});
  const double tau = 9.2103;
  const auto value = [&](const Eigen::RowVectorXd& row) {
    return detector.Evaluate(Eigen::MatrixXd(row), {1.0})(0, 0) / tau;
  };
  // Drift of feature 0: 0.01 sigma per cycle for 250 cycles (2.5 sigma in all), then held.
  // Over the last 100 drift-held cycles a fixed reference alarms on P(noncentral chi2_2 with
  // lambda 6.25 > 9.21) ~ 29 %; the adaptive one, a lagged offset of ~0.1 sigma, near 1 %.
  int fixed_alarms = 0, adaptive_alarms = 0;
  for (int k = 0; k < 350; ++k) {
    Eigen::RowVectorXd x(2);
    x << rng.Normal() + 0.01 * std::min(k, 250), rng.Normal();
    const double f = value(adaptive.Corrected(x, 1.0));
    adaptive.Update(x, 1.0, f);
    if (k >= 250) {
      fixed_alarms += value(x) > 1.0;
      adaptive_alarms += f > 1.0;
    }
  }
  EXPECT_GE(fixed_alarms, 15);
  EXPECT_LE(adaptive_alarms, 5);
  EXPECT_NEAR(adaptive.offset(0)(0), 2.5, 0.6);
  // A step fault of 6 sigma on feature 1 (D^2 ~ 36 >> tau): every cycle alarms, none is learned.
  const double offset1 = adaptive.offset(0)(1);
  int step_alarms = 0;
  for (int k = 0; k < 200; ++k) {
    Eigen::RowVectorXd x(2);
    x << rng.Normal() + 2.5, rng.Normal() + 6.0;
    const double f = value(adaptive.Corrected(x, 1.0));
    EXPECT_FALSE(adaptive.Update(x, 1.0, f) && f > 1.0);
    step_alarms += f > 1.0;
  }
  EXPECT_GE(step_alarms, 195);
  EXPECT_NEAR(adaptive.offset(0)(1), offset1, 0.3);
}

TEST(AdaptiveReferenceOptions, IsValid) {
  EXPECT_TRUE(AdaptiveReferenceOptions{}.IsValid(nullptr));
  std::string why;
  EXPECT_FALSE((AdaptiveReferenceOptions{.rate = 1.0}).IsValid(&why));
  EXPECT_NE(why.find("rate"), std::string::npos);
  EXPECT_FALSE((AdaptiveReferenceOptions{.margin = 1.0}).IsValid(nullptr));
  EXPECT_FALSE((AdaptiveReferenceOptions{.max_offset = 0.0}).IsValid(nullptr));
}

}  // namespace
}  // namespace emaphm::monitor
