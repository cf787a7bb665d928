#pragma once
// Validation protocol for recorded rig data with healthy and seeded-fault conditions, as in the
// Cranfield linear-actuator data set (docs/validation-cranfield.md; labels: cranfield_labels.h).
//
// Detectors (emaphm/monitor) are trained on healthy ("normal") cycles only. Each monitor's
// threshold is set for a target false-alarm fraction (of healthy cycles) from statistics of runs
// left out of training (monitor/threshold.h). A monitor combines one or more detector statistics
// s_j with their own thresholds tau_j into
//   f = max_j s_j / tau_j,
// thresholded again at the same false-alarm fraction on the held-out healthy values of f.
// Evaluation: on a separate test set, or, without one, by leave-one-run-out cross-validation
// (each fold retrains everything, including the inner leave-one-run-out thresholds, on the
// other runs). Isolation: a DirectionClassifier per monitor trained on the fault cycles of the
// training runs that the monitor detects; the stage-transfer test trains it on the low-severity
// half of each fault type's stages and tests on the high-severity half, and the reverse.

#include <map>
#include <string>
#include <vector>

#include "emaphm/monitor/adaptive_reference.h"
#include "emaphm/monitor/classifier.h"
#include "emaphm/monitor/pca_monitor.h"
#include "emaphm/validation/cranfield_labels.h"
#include "emaphm/validation/cycle.h"
#include "emaphm/validation/features.h"

namespace emaphm::validation {

/// One segmented cycle reduced to its features.
struct CycleRecord {
  std::string condition;
  RigFault fault = RigFault::kNone;
  int stage = 0;
  int run = 0;
  int cycle = 0;
  double load = 0.0;  ///< [N]
  std::string source;
  std::vector<double> features;  ///< CycleFeatureNames() order
};

/// Reduces a cycle to a record (segments it; throws InputError for unusable cycles or an
/// unknown condition label).
[[nodiscard]] CycleRecord MakeCycleRecord(const RigCycle& cycle,
                                          const SegmentationOptions& segmentation = {},
                                          const FeatureOptions& features = {});

struct ValidationOptions {
  /// [1] target fraction of healthy cycles above every monitor's threshold (per cycle, not per
  /// hour), in (0, 0.5).
  double false_alarm_fraction = 0.10;
  monitor::PcaOptions pca;  ///< explained variance >= 80 % by default
  double mahalanobis_shrinkage = 0.1;  ///< rig_model's
  double fusion_shrinkage = 0.3;       ///< fused's (more features, fewer cycles per feature)
  monitor::DirectionClassifierOptions classifier;
  /// Drift-following reference of the `fused_adaptive` monitor (adaptive_reference.h).
  monitor::AdaptiveReferenceOptions adaptation;
  FeatureOptions features;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// Name and one-line description of a monitor of the protocol.
struct MonitorInfo {
  std::string name;
  std::string description;
};
/// The protocol's monitors, in report order (descriptions count the configured features).
[[nodiscard]] std::vector<MonitorInfo> RigMonitors(const ValidationOptions& options);

struct MonitorResult {
  std::string name;
  std::string description;
  int healthy_cycles = 0;
  int false_alarms = 0;
  std::map<std::string, int> cycles;    ///< per condition label
  std::map<std::string, int> detected;  ///< per condition label
  std::map<std::string, std::map<long, int>> cycles_by_load, detected_by_load;  ///< load [kgf]
  /// confusion[true][predicted] over detected fault cycles (classes: RigFault order).
  int confusion[kRigFaultClasses][kRigFaultClasses] = {};
  int transfer_low_to_high[kRigFaultClasses][kRigFaultClasses] = {};
  int transfer_high_to_low[kRigFaultClasses][kRigFaultClasses] = {};
  std::vector<double> thresholds;  ///< component thresholds then the fused one (last fold)

  /// [1] false alarms / healthy cycles (NaN without healthy cycles).
  [[nodiscard]] double false_alarm_fraction() const;
  [[nodiscard]] double detection_rate(const std::string& condition) const;
  [[nodiscard]] static double Accuracy(const int m[kRigFaultClasses][kRigFaultClasses]);
  [[nodiscard]] static double BalancedAccuracy(const int m[kRigFaultClasses][kRigFaultClasses]);
};

struct ValidationReport {
  std::string mode;  ///< "leave-one-run-out" or "train-test"
  std::vector<int> train_runs, test_runs;
  int train_cycles = 0, test_cycles = 0, folds = 0;
  double false_alarm_target = 0.0;  ///< [1] ValidationOptions::false_alarm_fraction
  std::vector<MonitorResult> monitors;
};

/// Parses a list of run numbers such as "1-4" or "1,3,5-7" (ranges inclusive; sorted, without
/// repeats). Throws InputError naming `option` for anything else or an empty list.
[[nodiscard]] std::vector<int> ParseRunList(const std::string& text, const std::string& option);

/// The records whose run is in `runs` (order kept).
[[nodiscard]] std::vector<CycleRecord> SelectRuns(const std::vector<CycleRecord>& records,
                                                  const std::vector<int>& runs);

/// Runs the protocol. `test` empty -> leave-one-run-out over the runs of `train`. Throws
/// InputError when the training data have fewer than 2 runs with healthy cycles.
[[nodiscard]] ValidationReport RunRigValidation(const std::vector<CycleRecord>& train,
                                                const std::vector<CycleRecord>& test,
                                                const ValidationOptions& options = {});

}  // namespace emaphm::validation
