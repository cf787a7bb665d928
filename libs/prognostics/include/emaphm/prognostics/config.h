#pragma once
// The prognostics configuration file (YAML; docs/prognostics.md, examples/prognostics/): the
// progression law and its parameters, the expected use, the end-of-life threshold, the filter
// and prediction options, the data channels, the metrics and the synthetic evaluation. Every
// key is checked; errors name file:line:column and the key.

#include <string>

#include "emaphm/core/yaml.h"
#include "emaphm/prognostics/synthetic.h"

namespace emaphm::prognostics {

struct PrognosticsConfig {
  std::string source;  ///< the file
  degradation::ProgressionModel progression;
  degradation::Usage usage;  ///< expected future use
  PrognoserOptions prognoser;
  TrackingOptions tracking;
  MeasurementChannels channels;
  MetricOptions metrics;
  /// [1] central probability of the reported RUL interval (rul_lower_s, rul_upper_s).
  double interval_probability = 0.9;
  /// Synthetic-law evaluation (section `evaluation`); its usage defaults to `usage`.
  SyntheticOptions synthetic;
  degradation::Usage evaluation_usage;
  bool has_evaluation = false;
};

[[nodiscard]] PrognosticsConfig ParsePrognosticsConfig(const yaml::Node& root);
[[nodiscard]] PrognosticsConfig LoadPrognosticsConfig(const std::string& path);

/// The prognoser model of a configuration (validated).
[[nodiscard]] PrognoserModel MakePrognoserModel(const PrognosticsConfig& config);

}  // namespace emaphm::prognostics
