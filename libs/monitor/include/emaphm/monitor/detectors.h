#pragma once
// Healthy-reference detectors over feature vectors (one row per observation, e.g. per motion
// cycle), each with a load covariate per row (load_conditioning.h).
//
// A FeatureDetector maps feature vectors to one or more non-negative statistics that grow with
// the departure from the healthy reference; every detector is fitted on healthy rows only.

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "emaphm/monitor/load_conditioning.h"
#include "emaphm/monitor/pca_monitor.h"

namespace emaphm::monitor {

class FeatureDetector {
 public:
  virtual ~FeatureDetector() = default;
  [[nodiscard]] virtual std::vector<std::string> statistic_names() const = 0;
  /// Fits on healthy rows.
  virtual void Fit(const Eigen::MatrixXd& x, const std::vector<double>& load) = 0;
  /// Statistics of each row (rows x statistic_names().size()).
  [[nodiscard]] virtual Eigen::MatrixXd Evaluate(const Eigen::MatrixXd& x,
                                                 const std::vector<double>& load) const = 0;
  /// A new, unfitted detector with the same configuration.
  [[nodiscard]] virtual std::unique_ptr<FeatureDetector> Clone() const = 0;
};

/// PCA T^2 and Q on the selected feature columns, optionally on load-conditioned residuals.
class PcaDetector final : public FeatureDetector {
 public:
  PcaDetector(std::vector<int> columns, bool load_conditioned, PcaOptions options)
      : columns_(std::move(columns)), conditioned_(load_conditioned), options_(options) {}
  [[nodiscard]] std::vector<std::string> statistic_names() const override { return {"T2", "Q"}; }
  void Fit(const Eigen::MatrixXd& x, const std::vector<double>& load) override;
  [[nodiscard]] Eigen::MatrixXd Evaluate(const Eigen::MatrixXd& x,
                                         const std::vector<double>& load) const override;
  [[nodiscard]] std::unique_ptr<FeatureDetector> Clone() const override {
    return std::make_unique<PcaDetector>(columns_, conditioned_, options_);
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
///
/// `references` (empty, or one per column): feature j is x[columns[j]] - x[references[j]] when
/// references[j] >= 0 (e.g. a current level referred to the same observation's standstill
/// current, which cancels a common offset drift of the sensor).
class MahalanobisDetector final : public FeatureDetector {
 public:
  MahalanobisDetector(std::vector<int> columns, double shrinkage, std::vector<int> references = {})
      : columns_(std::move(columns)), references_(std::move(references)), shrinkage_(shrinkage) {}
  [[nodiscard]] std::vector<std::string> statistic_names() const override { return {"D2"}; }
  void Fit(const Eigen::MatrixXd& x, const std::vector<double>& load) override;
  [[nodiscard]] Eigen::MatrixXd Evaluate(const Eigen::MatrixXd& x,
                                         const std::vector<double>& load) const override;
  [[nodiscard]] std::unique_ptr<FeatureDetector> Clone() const override {
    return std::make_unique<MahalanobisDetector>(columns_, shrinkage_, references_);
  }

 private:
  [[nodiscard]] Eigen::MatrixXd Select(const Eigen::MatrixXd& x) const;
  std::vector<int> columns_;
  std::vector<int> references_;
  double shrinkage_;
  LoadConditioning conditioning_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

/// The selected columns of `x`.
[[nodiscard]] Eigen::MatrixXd SelectColumns(const Eigen::MatrixXd& x,
                                            const std::vector<int>& columns);

}  // namespace emaphm::monitor
