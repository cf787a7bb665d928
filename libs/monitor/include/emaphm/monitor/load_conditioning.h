#pragma once
// Removal of the operating-point dependence of feature vectors (a "load" covariate per row).
//
// Over healthy rows, feature j is regressed on the basis b(F) = [1, F, |F|] of the load F (fewer
// terms when fewer distinct loads are present), and rows are mapped to standardized residuals
//   r_j = (x_j - b(F)^T beta_j) / s_j,   s_j^2 = sum of squared residuals / (n - p).
// When the loads come in discrete levels (at most 10 levels, every load within 0.5 % of its
// level's first value, each level holding at least 5 rows), each level gets its own mean and
// standard deviation instead (heteroscedastic conditioning); a load that matches no level falls
// back to the regression.

#include <Eigen/Dense>
#include <vector>

namespace emaphm::monitor {

class LoadConditioning {
 public:
  /// `conditioned` = false uses the basis [1] only (plain standardization over all loads).
  explicit LoadConditioning(bool conditioned = true) : conditioned_(conditioned) {}
  /// Fits on rows of `x` (rows x features) with loads `load` (one per row, any unit).
  void Fit(const Eigen::MatrixXd& x, const std::vector<double>& load);
  /// Standardized residuals r of each row (same shape as `x`).
  [[nodiscard]] Eigen::MatrixXd Residuals(const Eigen::MatrixXd& x,
                                          const std::vector<double>& load) const;
  /// Index of the discrete load level that `load` belongs to, -1 when none (no levels fitted, or
  /// a load not seen in training).
  [[nodiscard]] int LevelOf(double load) const;
  /// Healthy mean of the features at level `level` (0 <= level < number of levels).
  [[nodiscard]] Eigen::RowVectorXd LevelMean(int level) const { return level_mean_.row(level); }
  /// Healthy standard deviation of the features at level `level`.
  [[nodiscard]] Eigen::RowVectorXd LevelScale(int level) const { return level_scale_.row(level); }
  /// p, the number of regression terms fitted (1, 2 or 3).
  [[nodiscard]] int basis_size() const { return basis_size_; }

 private:
  [[nodiscard]] Eigen::RowVectorXd Basis(double load) const;
  static constexpr int kMinLevelCycles = 5;
  bool conditioned_ = true;
  std::vector<double> levels_;
  Eigen::MatrixXd level_mean_, level_scale_;  // levels x features
  int basis_size_ = 1;
  Eigen::MatrixXd beta_;   // basis x features
  Eigen::VectorXd scale_;  // features
};

}  // namespace emaphm::monitor
