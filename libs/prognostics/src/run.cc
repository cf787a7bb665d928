#include "emaphm/prognostics/run.h"

#include <fmt/format.h>

#include <cmath>

#include "emaphm/core/error.h"

namespace emaphm::prognostics {

PrognosisRun RunPrognosis(const PrognosticsConfig& config, const TimeSeries& data,
                          const std::string& source, std::optional<double> truth_end_of_life) {
  const PrognoserModel model = MakePrognoserModel(config);
  const MeasurementSeries series = ExtractMeasurements(data, config.channels, model, source);
  const double first = series.time.front(), last = series.time.back();
  if (truth_end_of_life) {
    const double t = *truth_end_of_life;
    if (!std::isfinite(t) || t <= first || t > last) {
      throw InputError(
          fmt::format("--truth-eol {}: outside the data of {} (measurements from {} s to {} s)", t,
                      source, first, last));
    }
  }
  PrognoserData workspace(model);
  PrognosisRun run;
  run.tracking = Track(model, &workspace, series, config.tracking);
  run.truth_end_of_life = truth_end_of_life;
  if (truth_end_of_life) {
    run.metrics = EvaluateTrajectory(run.tracking.predictions, *truth_end_of_life, config.metrics);
  }
  return run;
}

EvaluationSummary EvaluateConfigSynthetic(const PrognosticsConfig& config, int runs,
                                          uint64_t first_seed, int threads,
                                          const std::function<void()>& between_runs) {
  if (!config.has_evaluation) {
    throw InputError(
        SourceMark{config.source, 0, 0}, "evaluation",
        "no 'evaluation' section: the synthetic evaluation needs its "
        "measurement_sigma (and optionally measurement_interval, max_duration, usage)");
  }
  EvaluationOptions o;
  o.runs = runs;
  o.first_seed = first_seed;
  o.threads = threads;
  o.synthetic = config.synthetic;
  o.tracking = config.tracking;
  o.metrics = config.metrics;
  o.between_runs = between_runs;
  return EvaluateSynthetic(MakePrognoserModel(config), config.evaluation_usage, o);
}

}  // namespace emaphm::prognostics
