#pragma once
// JSON forms of the prognostics results (docs/prognostics.md lists every key). Numbers that are
// not finite (a RUL beyond the horizon, an undefined metric) are null.

#include <nlohmann/json.hpp>
#include <optional>

#include "emaphm/prognostics/config.h"

namespace emaphm::prognostics {

/// "0.5" for 0.5, "0.0" for 0: the key of a lambda or a probability level.
[[nodiscard]] std::string LevelKey(double value);

/// The metrics of one trajectory.
[[nodiscard]] nlohmann::json MetricsToJson(const TrajectoryMetrics& m, const MetricOptions& o);

/// `prognose run` summary: the predictions (time_s, rul_median_s, rul_lower_s, rul_upper_s,
/// rul_q25_s, rul_q75_s, end_of_life_median_s, severity_mean, severity_sd), end_of_life_s (the
/// median predicted end of life at the last prediction, with its interval), the counts, and the
/// metrics when the truth is known.
[[nodiscard]] nlohmann::json TrackingToJson(const TrackingResult& result,
                                            const PrognosticsConfig& config,
                                            const std::optional<double>& truth_end_of_life,
                                            const TrajectoryMetrics* metrics);

/// `prognose evaluate` report: runs, alpha_lambda_pass_fraction, interval_coverage,
/// relative_accuracy_median (per lambda), prognostic_horizon_fraction_median, ... and per_run.
[[nodiscard]] nlohmann::json EvaluationToJson(const EvaluationSummary& s,
                                              const PrognosticsConfig& config);

}  // namespace emaphm::prognostics
