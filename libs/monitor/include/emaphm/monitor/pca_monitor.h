#pragma once
// Principal component analysis monitor: the classical multivariate statistical process
// monitoring scheme (standardize, PCA, Hotelling T^2 and Q/SPE with per-feature
// contributions), fitted on healthy data.
//
// With z = (x - mean) / scale (scale = sample standard deviation, n - 1), R = Z^T Z / (n - 1)
// = V diag(lambda) V^T (lambda descending), the first k columns P of V retained (k = smallest
// number of components whose cumulative explained variance sum(lambda_1..k) / sum(lambda)
// reaches `explained_variance`), scores t = P^T z:
//   T^2 = sum_{i<=k} t_i^2 / lambda_i
//   Q   = || z - P t ||^2                            (squared prediction error)
// Contributions (each sums to its statistic):
//   c_T2_j = z_j * sum_{i<=k} p_ji t_i / lambda_i     c_Q_j = (z_j - (P t)_j)^2

#include <Eigen/Dense>
#include <string>

namespace emaphm::monitor {

struct PcaOptions {
  double explained_variance = 0.8;  ///< fraction in (0, 1]
  int max_components = 0;           ///< 0 = no limit
  [[nodiscard]] bool IsValid(std::string* error) const;
};

class PcaMonitor {
 public:
  struct Statistics {
    double t2 = 0.0;
    double q = 0.0;
  };

  /// Fits on the rows of `x` (samples x features, at least 2 rows). Features with zero
  /// variance get scale 1 (they then contribute only through Q).
  [[nodiscard]] static PcaMonitor Fit(const Eigen::MatrixXd& x, const PcaOptions& options = {});

  [[nodiscard]] Statistics Evaluate(const Eigen::VectorXd& x) const;
  [[nodiscard]] Eigen::VectorXd T2Contributions(const Eigen::VectorXd& x) const;
  [[nodiscard]] Eigen::VectorXd QContributions(const Eigen::VectorXd& x) const;

  [[nodiscard]] int components() const { return int(loadings_.cols()); }
  [[nodiscard]] const Eigen::VectorXd& mean() const { return mean_; }
  [[nodiscard]] const Eigen::VectorXd& scale() const { return scale_; }
  /// All eigenvalues of the correlation matrix, descending.
  [[nodiscard]] const Eigen::VectorXd& eigenvalues() const { return eigenvalues_; }
  /// Retained eigenvectors (features x components).
  [[nodiscard]] const Eigen::MatrixXd& loadings() const { return loadings_; }
  [[nodiscard]] double explained_variance() const { return explained_; }

 private:
  Eigen::VectorXd Standardize(const Eigen::VectorXd& x) const;
  Eigen::VectorXd mean_, scale_, eigenvalues_;
  Eigen::MatrixXd loadings_;
  double explained_ = 0.0;
};

}  // namespace emaphm::monitor
