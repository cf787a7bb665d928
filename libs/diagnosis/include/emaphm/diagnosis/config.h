#pragma once
// The diagnosis configuration file (YAML, docs/diagnosis.md "Configuration"):
//
//   calibration: landing-gear.calibration.json  # written by `emaphm diagnose calibrate`
//   model: {lead: 0.005, gear_ratio: 3, current_limit: 7, torque_constant: 0.5, ...}
//   channel_map: {...}          # optional: how a recorded file's columns map to channels
//   input: {skip_nan: false}
//   window: {length: 1.0, step: 0.25, bin: 0.01, limit_guard: 0.005}
//   estimator: {loss: huber, loss_scale: 2, ...}
//   recursive: {enabled: true, forgetting_time: 2, ...}
//   detection: {false_alarm_rate: 0.1, persistence: 2, ...}   # false alarms per hour
//   evaluation: {full_scale: {...}, detect_level: {...}, mild_fraction: 0.3}
//   calibration_solver: {max_iterations: 100, loss_scale: 3}   # `diagnose calibrate`'s fit
//
// Every key is checked (a misspelt key is an error naming file, line, column and key).

#include <optional>
#include <string>

#include "emaphm/core/yaml.h"
#include "emaphm/diagnosis/diagnosis.h"
#include "emaphm/diagnosis/evaluation.h"

namespace emaphm::diagnosis {

struct DiagnosisConfig {
  std::string source;            ///< config file path
  ReducedModelParams model;      ///< geometry, ratings, calibration start values
  std::string calibration_path;  ///< resolved against the config's directory ("" = none)
  SourceMark calibration_mark;
  std::optional<yaml::Node> channel_map;  ///< parsed by the caller (libs/io)
  DiagnosisOptions options;
  EvaluationOptions evaluation;
};

/// Loads and validates a configuration file. Throws InputError on any bad entry.
[[nodiscard]] DiagnosisConfig LoadDiagnosisConfig(const std::string& path);
/// Same, from a parsed node (`base_dir` resolves relative paths).
[[nodiscard]] DiagnosisConfig ParseDiagnosisConfig(const yaml::Node& root,
                                                   const std::string& base_dir);

}  // namespace emaphm::diagnosis
