// KDE thresholds and leave-one-group-out threshold selection on synthetic data with a known
// distribution.
#include "emaphm/monitor/threshold.h"

#include <gtest/gtest.h>

#include <cmath>

#include "emaphm/core/random.h"
#include "emaphm/monitor/kde.h"

namespace emaphm::monitor {
namespace {

double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

TEST(GaussianKde, TwoPointCdfAndQuantileByHand) {
  // Samples {0, 1}, h = 1: F(x) = (Phi(x) + Phi(x - 1)) / 2, f(x) = (phi(x) + phi(x - 1)) / 2.
  const GaussianKde kde({0.0, 1.0}, 1.0);
  for (double x : {-2.0, 0.0, 0.5, 1.7, 3.0}) {
    EXPECT_NEAR(kde.Cdf(x), 0.5 * (Phi(x) + Phi(x - 1.0)), 1e-14);
    const double pdf =
        0.5 * (std::exp(-0.5 * x * x) + std::exp(-0.5 * (x - 1) * (x - 1))) / std::sqrt(2.0 * M_PI);
    EXPECT_NEAR(kde.Pdf(x), pdf, 1e-14);
  }
  EXPECT_NEAR(kde.Quantile(0.5), 0.5, 1e-9);  // symmetric about 0.5
  EXPECT_NEAR(kde.Cdf(kde.Quantile(0.9)), 0.9, 1e-10);
}

TEST(GaussianKde, SilvermanBandwidth) {
  // 1..9: s = sqrt(7.5) = 2.7386, IQR = 7 - 3 = 4 -> 4/1.34 = 2.985; h = 0.9 s n^-0.2.
  std::vector<double> v;
  for (int i = 1; i <= 9; ++i) v.push_back(i);
  const GaussianKde kde(v);
  EXPECT_NEAR(kde.bandwidth(), 0.9 * std::sqrt(7.5) * std::pow(9.0, -0.2), 1e-12);
}

// The threshold for a 10 % false-alarm rate, learned from 2000 healthy N(0,1) statistics,
// gives 10 % false alarms on 100 000 fresh healthy statistics (and is near 1.2816), and the
// same for 5 % on chi-square(3) statistics (T^2-like, skewed).
TEST(Threshold, RequestedFalseAlarmRateOnSyntheticData) {
  RandomStream train(1, "train"), fresh(2, "fresh");
  std::vector<double> normal;
  for (int i = 0; i < 2000; ++i) normal.push_back(train.Normal());
  const double t10 = ThresholdForFalseAlarmFraction(normal, 0.10);
  EXPECT_NEAR(t10, 1.2816, 0.08);
  std::vector<double> chi;
  for (int i = 0; i < 2000; ++i) {
    double s = 0;
    for (int k = 0; k < 3; ++k) s += std::pow(train.Normal(), 2);
    chi.push_back(s);
  }
  const double t05 = ThresholdForFalseAlarmFraction(chi, 0.05);
  EXPECT_NEAR(t05, 7.815, 0.5);  // chi2(3) 95 % quantile
  int a10 = 0, a05 = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    if (fresh.Normal() > t10) ++a10;
    double s = 0;
    for (int k = 0; k < 3; ++k) s += std::pow(fresh.Normal(), 2);
    if (s > t05) ++a05;
  }
  EXPECT_NEAR(double(a10) / n, 0.10, 0.012);
  EXPECT_NEAR(double(a05) / n, 0.05, 0.01);
}

// Runs that drift: every group has its own offset (sd 0.5) on top of within-group noise (sd 0.5).
// Thresholds from leave-one-group-out statistics hold the requested false-alarm rate on new
// groups; thresholds from in-sample statistics of the same detector raise more alarms.
TEST(Threshold, LeaveOneGroupOutHoldsFarOnNewGroups) {
  RandomStream rng(3, "groups");
  const int groups = 30, per = 20;
  Eigen::MatrixXd x(groups * per, 2);
  std::vector<double> load(std::size_t(groups * per), 0.0);
  std::vector<int> group;
  for (int g = 0; g < groups; ++g) {
    const double o0 = 0.5 * rng.Normal(), o1 = 0.5 * rng.Normal();
    for (int i = 0; i < per; ++i) {
      x(g * per + i, 0) = o0 + 0.5 * rng.Normal();
      x(g * per + i, 1) = o1 + 0.5 * rng.Normal();
      group.push_back(g);
    }
  }
  const MahalanobisDetector proto({0, 1}, 0.05);
  const Eigen::MatrixXd held = LeaveOneGroupOutStatistics(proto, x, load, group);
  auto det = proto.Clone();
  det->Fit(x, load);
  const Eigen::MatrixXd in_sample = det->Evaluate(x, load);
  const double t_loro =
      ThresholdForFalseAlarmFraction({held.col(0).begin(), held.col(0).end()}, 0.1);
  const double t_in =
      ThresholdForFalseAlarmFraction({in_sample.col(0).begin(), in_sample.col(0).end()}, 0.1);
  EXPECT_GT(t_loro, t_in);
  // 400 new groups.
  int alarms_loro = 0, alarms_in = 0, n = 0;
  Eigen::MatrixXd y(per, 2);
  const std::vector<double> yl(per, 0.0);
  for (int g = 0; g < 400; ++g) {
    const double o0 = 0.5 * rng.Normal(), o1 = 0.5 * rng.Normal();
    for (int i = 0; i < per; ++i) {
      y(i, 0) = o0 + 0.5 * rng.Normal();
      y(i, 1) = o1 + 0.5 * rng.Normal();
    }
    const Eigen::MatrixXd s = det->Evaluate(y, yl);
    for (int i = 0; i < per; ++i, ++n) {
      alarms_loro += s(i, 0) > t_loro;
      alarms_in += s(i, 0) > t_in;
    }
  }
  const double far_loro = double(alarms_loro) / n, far_in = double(alarms_in) / n;
  EXPECT_NEAR(far_loro, 0.10, 0.04);
  EXPECT_GT(far_in, far_loro);
}

// f = max_j s_j / tau_j by hand: s = (2, 3), tau = (4, 2) -> max(0.5, 1.5) = 1.5; the fused
// statistic exceeds 1 exactly when some component exceeds its own threshold.
TEST(FusedStatistic, MaxOfNormalizedStatistics) {
  const std::vector<double> tau = {4.0, 2.0};
  EXPECT_DOUBLE_EQ(FusedStatistic(std::vector<double>{2.0, 3.0}, tau), 1.5);
  EXPECT_DOUBLE_EQ(FusedStatistic(std::vector<double>{2.0, 1.0}, tau), 0.5);
  EXPECT_DOUBLE_EQ(FusedStatistic(std::vector<double>{6.0}, std::vector<double>{4.0}), 1.5);
  RandomStream rng(5, "fused");
  for (int i = 0; i < 1000; ++i) {
    const std::vector<double> s = {5.0 * rng.Uniform(), 3.0 * rng.Uniform()};
    EXPECT_EQ(FusedStatistic(s, tau) > 1.0, s[0] > tau[0] || s[1] > tau[1]);
  }
}

}  // namespace
}  // namespace emaphm::monitor
