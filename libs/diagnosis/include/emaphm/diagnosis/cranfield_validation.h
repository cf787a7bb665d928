#pragma once
// Validation protocol for recorded rig data with healthy and seeded-fault conditions, as in the
// Cranfield linear-actuator data set (docs/validation-cranfield.md).
//
// Detectors are trained on healthy ("normal") cycles only. Each monitor's threshold is set for
// a target false-alarm rate from statistics of runs left out of training (threshold.h). A
// monitor combines one or more detector statistics s_j with their own thresholds tau_j into
//   f = max_j s_j / tau_j,
// thresholded again at the same false-alarm rate on the held-out healthy values of f.
// Evaluation: on a separate test set, or, without one, by leave-one-run-out cross-validation
// (each fold retrains everything, including the inner leave-one-run-out thresholds, on the
// other runs). Isolation: a DirectionClassifier per monitor trained on the fault cycles of the
// training runs that the monitor detects; the stage-transfer test trains it on the low-severity
// half of each fault type's stages and tests on the high-severity half, and the reverse.

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "emaphm/diagnosis/classifier.h"
#include "emaphm/diagnosis/features.h"
#include "emaphm/diagnosis/pca_monitor.h"

namespace emaphm::diagnosis {

enum class RigFault { kNone = -1, kLubrication = 0, kBacklash = 1, kSpalling = 2 };
inline constexpr int kRigFaultClasses = 3;
[[nodiscard]] const char* RigFaultName(RigFault f);

/// Fault type and stage of a condition label: "normal" -> (kNone, 0), "lackLubrication2" ->
/// (kLubrication, 2), "backlash1", "spalling8". False for an unknown label.
[[nodiscard]] bool ParseRigCondition(const std::string& label, RigFault* fault, int* stage);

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
  double false_alarm_rate = 0.10;  ///< target FAR for every monitor's threshold
  PcaOptions pca;                  ///< explained variance >= 80 % by default
  double mahalanobis_shrinkage = 0.1;
  DirectionClassifierOptions classifier;
  FeatureOptions features;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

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

  [[nodiscard]] double false_alarm_rate() const;
  [[nodiscard]] double detection_rate(const std::string& condition) const;
  [[nodiscard]] static double Accuracy(const int m[kRigFaultClasses][kRigFaultClasses]);
  [[nodiscard]] static double BalancedAccuracy(const int m[kRigFaultClasses][kRigFaultClasses]);
};

struct ValidationReport {
  std::string mode;  ///< "leave-one-run-out" or "train-test"
  std::vector<int> train_runs, test_runs;
  int train_cycles = 0, test_cycles = 0, folds = 0;
  double false_alarm_target = 0.0;
  std::vector<MonitorResult> monitors;
};

/// Runs the protocol. `test` empty -> leave-one-run-out over the runs of `train`. Throws
/// InputError when the training data have fewer than 2 runs with healthy cycles.
[[nodiscard]] ValidationReport RunRigValidation(const std::vector<CycleRecord>& train,
                                                const std::vector<CycleRecord>& test,
                                                const ValidationOptions& options = {});

/// JSON in the schema "emaphm.validation.rig/1" (docs/validation-cranfield.md).
[[nodiscard]] nlohmann::json ValidationReportToJson(const ValidationReport& report);
/// Side-by-side text table of the monitors.
[[nodiscard]] std::string FormatValidationReport(const ValidationReport& report);

}  // namespace emaphm::diagnosis
