#pragma once
// Fault-type isolation from the direction of a cycle's departure from the healthy reference.
//
// Input: load-conditioned standardized residuals r (load_conditioning.h). The classifier works on
// the unit direction u = r / ||r||, so a fault seen at one severity is recognised at another
// (a larger defect moves the features further along roughly the same direction). Class model:
// linear discriminant analysis with equal priors and a shrunk pooled covariance
//   S = (1 - a) W + a (tr(W)/d) I   (W = pooled within-class covariance of u),
//   class(u) = argmax_c  u^T S^{-1} mu_c - mu_c^T S^{-1} mu_c / 2.

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace emaphm::monitor {

struct DirectionClassifierOptions {
  double shrinkage = 0.05;  ///< a in (0, 1]
  [[nodiscard]] bool IsValid(std::string* error) const;
};

class DirectionClassifier {
 public:
  /// Rows of `r` are residual vectors, `labels` their class ids (any non-negative ints). Needs
  /// at least one sample; classes absent from training are never predicted.
  void Fit(const Eigen::MatrixXd& r, const std::vector<int>& labels,
           const DirectionClassifierOptions& options = {});
  [[nodiscard]] int Predict(const Eigen::VectorXd& r) const;
  [[nodiscard]] bool fitted() const { return !classes_.empty(); }

  /// u = r / ||r|| (zero vector stays zero).
  [[nodiscard]] static Eigen::VectorXd Direction(const Eigen::VectorXd& r);

 private:
  std::vector<int> classes_;
  Eigen::MatrixXd weights_;  // d x classes: S^{-1} mu_c
  Eigen::VectorXd offsets_;  // classes: -mu_c^T S^{-1} mu_c / 2
};

}  // namespace emaphm::monitor
