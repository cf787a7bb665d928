// PcaMonitor against a case worked by hand and against an independent SVD formulation.
#include "emaphm/monitor/pca_monitor.h"

#include <gtest/gtest.h>

#include <cmath>

#include "emaphm/core/random.h"

namespace emaphm::monitor {
namespace {

// Four points (1,2), (2,1), (3,4), (4,3): mean (2.5, 2.5), variances 5/3, covariance 1, so the
// correlation matrix is [[1, .6], [.6, 1]] with eigenvalues 1.6 (v = (1,1)/sqrt2) and 0.4.
// One component explains exactly 80 %. For x = (3.5, 2.5): z = (sqrt(.6), 0),
// t = sqrt(.6)/sqrt2 = sqrt(.3), T^2 = .3 / 1.6 = .1875, Q = |z|^2 - t^2 = .3, Q contributions
// (sqrt(.6) - sqrt(.15))^2 = .15 and (sqrt(.15))^2 = .15, T^2 contributions (.1875, 0).
TEST(PcaMonitor, HandWorkedTwoFeatureCase) {
  Eigen::MatrixXd x(4, 2);
  x << 1, 2, 2, 1, 3, 4, 4, 3;
  const PcaMonitor pca = PcaMonitor::Fit(x, PcaOptions{0.8, 0});
  ASSERT_EQ(pca.components(), 1);
  EXPECT_NEAR(pca.mean()(0), 2.5, 1e-14);
  EXPECT_NEAR(pca.scale()(1), std::sqrt(5.0 / 3.0), 1e-14);
  EXPECT_NEAR(pca.eigenvalues()(0), 1.6, 1e-12);
  EXPECT_NEAR(pca.eigenvalues()(1), 0.4, 1e-12);
  EXPECT_NEAR(pca.explained_variance(), 0.8, 1e-12);
  Eigen::VectorXd p(2);
  p << 3.5, 2.5;
  const auto s = pca.Evaluate(p);
  EXPECT_NEAR(s.t2, 0.1875, 1e-12);
  EXPECT_NEAR(s.q, 0.3, 1e-12);
  const Eigen::VectorXd cq = pca.QContributions(p);
  EXPECT_NEAR(cq(0), 0.15, 1e-12);
  EXPECT_NEAR(cq(1), 0.15, 1e-12);
  const Eigen::VectorXd ct = pca.T2Contributions(p);
  EXPECT_NEAR(ct(0), 0.1875, 1e-12);
  EXPECT_NEAR(ct(1), 0.0, 1e-12);
  // Needing more than 80 % keeps both components: T^2 is then the Mahalanobis distance
  // z^T R^-1 z = .6 / (1 - .36) = .9375 and Q = 0.
  const PcaMonitor full = PcaMonitor::Fit(x, PcaOptions{0.81, 0});
  ASSERT_EQ(full.components(), 2);
  EXPECT_NEAR(full.Evaluate(p).t2, 0.6 / 0.64, 1e-12);
  EXPECT_NEAR(full.Evaluate(p).q, 0.0, 1e-12);
}

// Second formulation: scores from the SVD of the standardized data matrix Z = U S V^T
// (lambda_i = s_i^2 / (n - 1)); T^2 over the first k, Q as the energy in the rest, and
// T^2_all = z^T R^{-1} z.
TEST(PcaMonitor, AgreesWithSvdFormulation) {
  RandomStream rng(7, "pca");
  const int n = 60, d = 6;
  Eigen::MatrixXd x(n, d);
  for (int i = 0; i < n; ++i) {
    const double a = rng.Normal(), b = rng.Normal();
    x(i, 0) = a + 0.1 * rng.Normal();
    x(i, 1) = 2.0 * a + 0.2 * rng.Normal() + 5.0;
    x(i, 2) = b + 0.3 * rng.Normal();
    x(i, 3) = a - b + 0.2 * rng.Normal();
    x(i, 4) = 0.5 * rng.Normal();
    x(i, 5) = 3.0 * b + rng.Normal();
  }
  const PcaMonitor pca = PcaMonitor::Fit(x, PcaOptions{0.8, 0});
  const int k = pca.components();
  ASSERT_GE(k, 1);
  ASSERT_LT(k, d);
  const Eigen::RowVectorXd mean = x.colwise().mean();
  Eigen::MatrixXd z = x.rowwise() - mean;
  const Eigen::RowVectorXd sd = (z.colwise().squaredNorm() / (n - 1.0)).cwiseSqrt();
  z = z.array().rowwise() / sd.array();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(z, Eigen::ComputeThinV);
  const Eigen::VectorXd lambda = svd.singularValues().cwiseAbs2() / (n - 1.0);
  // k is the smallest count reaching 80 % of the variance.
  EXPECT_GE(lambda.head(k).sum() / lambda.sum(), 0.8);
  EXPECT_LT(lambda.head(k - 1).sum() / lambda.sum(), 0.8);
  const Eigen::MatrixXd r = z.transpose() * z / (n - 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd xp(d);
    for (int j = 0; j < d; ++j) xp(j) = x(trial, j) + rng.Normal();
    const Eigen::VectorXd zp = ((xp.transpose() - mean).array() / sd.array()).transpose();
    const Eigen::VectorXd t = svd.matrixV().transpose() * zp;
    double t2 = 0.0, q = 0.0, t2_all = 0.0;
    for (int i = 0; i < d; ++i) {
      if (i < k)
        t2 += t(i) * t(i) / lambda(i);
      else
        q += t(i) * t(i);
      t2_all += t(i) * t(i) / lambda(i);
    }
    const auto s = pca.Evaluate(xp);
    EXPECT_NEAR(s.t2, t2, 1e-9 * (1 + t2));
    EXPECT_NEAR(s.q, q, 1e-9 * (1 + q));
    EXPECT_NEAR(t2_all, zp.dot(r.ldlt().solve(zp)), 1e-8 * (1 + t2_all));
    EXPECT_NEAR(pca.T2Contributions(xp).sum(), s.t2, 1e-9 * (1 + t2));
    EXPECT_NEAR(pca.QContributions(xp).sum(), s.q, 1e-9 * (1 + q));
  }
}

TEST(PcaMonitor, OptionsValidation) {
  std::string why;
  EXPECT_FALSE((PcaOptions{0.0, 0}).IsValid(&why));
  EXPECT_FALSE((PcaOptions{1.2, 0}).IsValid(&why));
  EXPECT_TRUE((PcaOptions{0.9, 2}).IsValid(&why));
}

}  // namespace
}  // namespace emaphm::monitor
