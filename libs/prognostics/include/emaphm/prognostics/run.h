#pragma once
// `emaphm prognose run` and `prognose evaluate --synthetic` in one call each, so the command
// only parses options, reads and writes files.

#include <functional>
#include <optional>
#include <string>

#include "emaphm/prognostics/config.h"

namespace emaphm::prognostics {

struct PrognosisRun {
  TrackingResult tracking;
  std::optional<double> truth_end_of_life;
  std::optional<TrajectoryMetrics> metrics;  ///< when the truth is given
};

/// Tracks the measurements of `data` (channels from the config) and, with a truth end of life,
/// scores the predictions. Throws InputError for missing channels, a truth time outside the
/// data ((first, last] measurement time) or no prediction before the truth.
[[nodiscard]] PrognosisRun RunPrognosis(const PrognosticsConfig& config, const TimeSeries& data,
                                        const std::string& source,
                                        std::optional<double> truth_end_of_life);

/// The synthetic-law evaluation of a configuration (its `evaluation` section; throws
/// InputError without one). `between_runs`: EvaluationOptions::between_runs.
[[nodiscard]] EvaluationSummary EvaluateConfigSynthetic(
    const PrognosticsConfig& config, int runs, uint64_t first_seed, int threads,
    const std::function<void()>& between_runs = {});

}  // namespace emaphm::prognostics
