#pragma once
// The training and evaluation of one fold of the rig validation protocol (rig_validation.h).

#include <Eigen/Dense>
#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "emaphm/monitor/adaptive_reference.h"
#include "emaphm/monitor/classifier.h"
#include "emaphm/monitor/detectors.h"
#include "emaphm/monitor/load_conditioning.h"
#include "emaphm/validation/rig_validation.h"

namespace emaphm::validation {

/// A monitor: statistics (detector, statistic) fused by max s_j / tau_j, and the feature columns
/// its isolation classifier sees.
struct MonitorSpec {
  MonitorInfo info;
  std::vector<std::pair<int, int>> components;
  std::vector<int> isolation_columns;
  bool isolation_conditioned = true;
  /// Evaluated against an AdaptiveReference (ValidationOptions::adaptation), one stream per
  /// source file in (run, cycle) order.
  bool adaptive = false;
};

class Protocol {
 public:
  /// `max_stage`: the highest stage of each fault type in the data (splits low / high severity).
  Protocol(const ValidationOptions& options, std::map<RigFault, int> max_stage);

  [[nodiscard]] const std::vector<MonitorSpec>& specs() const { return specs_; }

  /// Fits the detectors, thresholds and classifiers on `train`.
  void Train(const std::vector<const CycleRecord*>& train);
  /// Adds the results on `test` to `results` (one per spec).
  void Evaluate(const std::vector<const CycleRecord*>& test,
                std::vector<MonitorResult>* results) const;

 private:
  struct Matrices {
    Eigen::MatrixXd x;
    std::vector<double> load;
    std::vector<int> run;
  };
  [[nodiscard]] static Matrices Assemble(const std::vector<const CycleRecord*>& rows);
  [[nodiscard]] bool IsLow(const CycleRecord& r) const;
  [[nodiscard]] std::vector<Eigen::MatrixXd> EvaluateDetectors(const Matrices& m) const;
  /// f = max_j s_j / tau_j of monitor m for row i, with its component thresholds (which Train
  /// sets before it appends the fused threshold last).
  [[nodiscard]] double Fused(std::size_t m, const std::vector<Eigen::MatrixXd>& stats,
                             Eigen::Index i) const;
  /// f / tau_f of monitor m for every row of `test` (alarm when > 1).
  [[nodiscard]] std::vector<double> MonitorValues(std::size_t m,
                                                  const std::vector<const CycleRecord*>& test,
                                                  const Matrices& t,
                                                  const std::vector<Eigen::MatrixXd>& stats) const;
  void TrainClassifiers(std::size_t m, const std::vector<const CycleRecord*>& faulty,
                        const Eigen::MatrixXd& residuals, const std::vector<bool>& detected);

  ValidationOptions options_;
  std::map<RigFault, int> max_stage_;
  std::vector<std::unique_ptr<monitor::FeatureDetector>> prototypes_;
  std::vector<std::unique_ptr<monitor::FeatureDetector>> fitted_;
  std::vector<MonitorSpec> specs_;
  std::vector<std::vector<double>> thresholds_;
  std::vector<monitor::LoadConditioning> conditioning_;
  monitor::AdaptiveReference reference_;
  std::vector<std::array<monitor::DirectionClassifier, 3>> classifiers_;
};

/// The monitors and the detectors they read, for `options` (detector indices into `detectors`).
[[nodiscard]] std::vector<MonitorSpec> MonitorSpecs(
    const ValidationOptions& options,
    std::vector<std::unique_ptr<monitor::FeatureDetector>>* detectors);

}  // namespace emaphm::validation
