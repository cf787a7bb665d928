// DirectionClassifier: recognises fault directions independent of severity.
#include "emaphm/monitor/classifier.h"

#include <gtest/gtest.h>

#include "emaphm/core/random.h"

namespace emaphm::monitor {
namespace {

// Three classes whose residuals lie along fixed directions d_c with noise; trained at severity
// 3 (|r| ~ 3), tested at severity 12: a classifier of the direction must still be right,
// because u = r/|r| does not depend on the severity.
TEST(DirectionClassifier, GeneralisesAcrossSeverity) {
  RandomStream rng(5, "dirs");
  const int d = 6;
  Eigen::MatrixXd dirs(3, d);
  dirs << 1, 1, 0, 0, 0, 0,  //
      0, 0, 1, -1, 0, 0,     //
      -1, 0, 0, 0, 1, 1;
  for (int c = 0; c < 3; ++c) dirs.row(c).normalize();
  const auto sample = [&](int c, double severity) {
    Eigen::VectorXd r = severity * dirs.row(c).transpose();
    for (int j = 0; j < d; ++j) r(j) += rng.Normal();
    return r;
  };
  Eigen::MatrixXd train(90, d);
  std::vector<int> labels;
  for (int i = 0; i < 90; ++i) {
    train.row(i) = sample(i % 3, 3.0).transpose();
    labels.push_back(10 + i % 3);  // arbitrary label values are kept
  }
  DirectionClassifier clf;
  clf.Fit(train, labels);
  int ok = 0;
  for (int i = 0; i < 300; ++i) ok += clf.Predict(sample(i % 3, 12.0)) == 10 + i % 3;
  EXPECT_GE(ok, 290);
  // The direction of a zero vector stays zero (no division by zero).
  EXPECT_EQ(DirectionClassifier::Direction(Eigen::VectorXd::Zero(3)).norm(), 0.0);
}

TEST(DirectionClassifier, SingleClassAlwaysPredicted) {
  Eigen::MatrixXd r(2, 2);
  r << 1, 0, 2, 0.1;
  DirectionClassifier clf;
  clf.Fit(r, {4, 4});
  Eigen::VectorXd x(2);
  x << -1, 5;
  EXPECT_EQ(clf.Predict(x), 4);
}

}  // namespace
}  // namespace emaphm::monitor
