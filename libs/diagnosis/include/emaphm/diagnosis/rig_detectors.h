#pragma once
// Healthy-reference detectors over per-cycle feature vectors of a test rig.
//
// LoadConditioning removes the operating-point dependence of each feature: over healthy
// cycles it regresses feature j on the basis b(F) = [1, F, |F|] of the external load F (fewer
// terms when fewer distinct loads are present), and returns standardized residuals
//   r_j = (x_j - b(F)^T beta_j) / s_j,   s_j^2 = sum of squared residuals / (n - p).
// When the loads come in discrete levels (every level within 0.5 % of its first value holding
// at least `min_level_cycles` cycles), each level gets its own mean and standard deviation
// instead (heteroscedastic conditioning); a load that matches no level falls back to the
// regression.
//
// A RigDetector maps feature vectors to one or more non-negative statistics that grow with the
// departure from the healthy reference; every detector is fitted on healthy cycles only.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "emaphm/diagnosis/pca_monitor.h"

namespace emaphm::diagnosis {

class LoadConditioning {
 public:
  /// `conditioned` = false uses the basis [1] only (plain standardization over all loads).
  explicit LoadConditioning(bool conditioned = true) : conditioned_(conditioned) {}
  /// Fits on rows of `x` (cycles x features) with loads `load` [N].
  void Fit(const Eigen::MatrixXd& x, const std::vector<double>& load);
  [[nodiscard]] Eigen::MatrixXd Residuals(const Eigen::MatrixXd& x,
                                          const std::vector<double>& load) const;
  [[nodiscard]] int basis_size() const { return basis_size_; }

 private:
  [[nodiscard]] Eigen::RowVectorXd Basis(double load) const;
  static constexpr int kMinLevelCycles = 5;
  [[nodiscard]] int LevelOf(double load) const;
  bool conditioned_ = true;
  std::vector<double> levels_;
  Eigen::MatrixXd level_mean_, level_scale_;  // levels x features
  int basis_size_ = 1;
  Eigen::MatrixXd beta_;   // basis x features
  Eigen::VectorXd scale_;  // features
};

class RigDetector {
 public:
  virtual ~RigDetector() = default;
  [[nodiscard]] virtual std::vector<std::string> statistic_names() const = 0;
  /// Fits on healthy cycles.
  virtual void Fit(const Eigen::MatrixXd& x, const std::vector<double>& load) = 0;
  /// Statistics of each row (rows x statistic_names().size()).
  [[nodiscard]] virtual Eigen::MatrixXd Evaluate(const Eigen::MatrixXd& x,
                                                 const std::vector<double>& load) const = 0;
  /// A new, unfitted detector with the same configuration.
  [[nodiscard]] virtual std::unique_ptr<RigDetector> Clone() const = 0;
};

/// PCA T^2 and Q on the selected feature columns, optionally on load-conditioned residuals.
class PcaRigDetector final : public RigDetector {
 public:
  PcaRigDetector(std::vector<int> columns, bool load_conditioned, PcaOptions options)
      : columns_(std::move(columns)), conditioned_(load_conditioned), options_(options) {}
  [[nodiscard]] std::vector<std::string> statistic_names() const override { return {"T2", "Q"}; }
  void Fit(const Eigen::MatrixXd& x, const std::vector<double>& load) override;
  [[nodiscard]] Eigen::MatrixXd Evaluate(const Eigen::MatrixXd& x,
                                         const std::vector<double>& load) const override;
  [[nodiscard]] std::unique_ptr<RigDetector> Clone() const override {
    return std::make_unique<PcaRigDetector>(columns_, conditioned_, options_);
  }
  [[nodiscard]] const PcaMonitor& pca() const { return pca_; }

 private:
  std::vector<int> columns_;
  bool conditioned_;
  PcaOptions options_;
  LoadConditioning conditioning_;
  PcaMonitor pca_;
};

/// Squared Mahalanobis distance of load-conditioned residuals of the selected columns, with a
/// shrinkage covariance S = (1 - a) C + a I (C = residual correlation matrix):
///   D^2 = r^T S^{-1} r.
class MahalanobisRigDetector final : public RigDetector {
 public:
  MahalanobisRigDetector(std::vector<int> columns, double shrinkage)
      : columns_(std::move(columns)), shrinkage_(shrinkage) {}
  [[nodiscard]] std::vector<std::string> statistic_names() const override { return {"D2"}; }
  void Fit(const Eigen::MatrixXd& x, const std::vector<double>& load) override;
  [[nodiscard]] Eigen::MatrixXd Evaluate(const Eigen::MatrixXd& x,
                                         const std::vector<double>& load) const override;
  [[nodiscard]] std::unique_ptr<RigDetector> Clone() const override {
    return std::make_unique<MahalanobisRigDetector>(columns_, shrinkage_);
  }

 private:
  std::vector<int> columns_;
  double shrinkage_;
  LoadConditioning conditioning_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

/// Largest absolute load-conditioned residual over the selected columns: max_j |r_j|.
class MaxResidualRigDetector final : public RigDetector {
 public:
  explicit MaxResidualRigDetector(std::vector<int> columns) : columns_(std::move(columns)) {}
  [[nodiscard]] std::vector<std::string> statistic_names() const override { return {"max_r"}; }
  void Fit(const Eigen::MatrixXd& x, const std::vector<double>& load) override;
  [[nodiscard]] Eigen::MatrixXd Evaluate(const Eigen::MatrixXd& x,
                                         const std::vector<double>& load) const override;
  [[nodiscard]] std::unique_ptr<RigDetector> Clone() const override {
    return std::make_unique<MaxResidualRigDetector>(columns_);
  }

 private:
  std::vector<int> columns_;
  LoadConditioning conditioning_;
};

/// The selected columns of `x`.
[[nodiscard]] Eigen::MatrixXd SelectColumns(const Eigen::MatrixXd& x, const std::vector<int>& columns);

}  // namespace emaphm::diagnosis
