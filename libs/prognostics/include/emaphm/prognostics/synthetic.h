#pragma once
// Synthetic-law trajectories with known truth, and the prognoser's evaluation on many of them.
//
// A trajectory is one unit: its rate multipliers drawn from the law's between-unit scatter
// (ln m_k ~ N(0, scatter_k^2), drifting with the law's volatility), its use a sequence of
// missions of the usage's mission_duration, each a duty segment drawn from the true usage mix
// with the segments' fractions as probabilities (the mix's mean when mission_duration is 0),
// its damage advanced exactly by the law, and its
// severity measured every `measurement_interval` with Gaussian noise of `measurement_sigma`.
// The truth end of life is the exact time the severity reaches the threshold. These are
// "synthetic-law trajectories": they test the filter, the predictor and the metrics on a
// well-specified model; the simulator's run-to-failure trajectories (with diagnosis in the
// loop) are a separate, later evaluation.
//
// Seeds: trajectory r uses seed first_seed + r for its streams ("synthetic.unit",
// "synthetic.usage", "synthetic.noise") and for the prognoser, so the results are the same
// whatever the thread count.

#include <cstdint>
#include <functional>
#include <vector>

#include "emaphm/prognostics/tracking.h"

namespace emaphm::prognostics {

struct SyntheticOptions {
  double measurement_interval = 60.0;  ///< [s]
  double measurement_sigma = 0.0;      ///< severity unit (required, > 0)
  double max_duration = 1.0e9;         ///< [s] a unit not failed by then has no end of life
  /// The prognoser is told each interval's true mean stress (measured usage); otherwise it
  /// assumes the expected stress for the past too.
  bool measured_usage = true;

  [[nodiscard]] bool IsValid(std::string* error) const;
};

struct SyntheticTrajectory {
  MeasurementSeries series;           ///< measurements before the end of life
  std::vector<double> true_severity;  ///< at each measurement
  double end_of_life = 0.0;           ///< [s] +inf if not reached within max_duration
  double multipliers[degradation::kMaxRateParameters] = {1.0, 1.0};  ///< the unit's m at t = 0
};

/// One trajectory of `model` under `usage` to the threshold `end_of_life_severity`.
[[nodiscard]] SyntheticTrajectory GenerateTrajectory(const degradation::ProgressionModel& model,
                                                     const degradation::Usage& usage,
                                                     const SyntheticOptions& options,
                                                     double end_of_life_severity, uint64_t seed);

struct EvaluationOptions {
  int runs = 100;
  uint64_t first_seed = 1;
  int threads = 1;
  SyntheticOptions synthetic;
  TrackingOptions tracking;
  MetricOptions metrics;
  /// Called before each run (on every worker thread): a cancellation hook. What it throws
  /// stops the hand-out of runs and is rethrown by the evaluation. Empty = none.
  std::function<void()> between_runs;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

struct RunEvaluation {
  uint64_t seed = 0;
  double end_of_life = 0.0;   ///< [s] truth (+inf: none)
  bool evaluated = false;     ///< reached its end of life with a prediction before it
  TrajectoryMetrics metrics;  ///< valid when evaluated
};

struct EvaluationSummary {
  int runs = 0;
  int evaluated = 0;  ///< runs with an end of life and a prediction before it
  std::vector<double> lambdas;
  std::vector<double> alpha_lambda_pass_fraction;  ///< per lambda, over the evaluated runs
  std::vector<double> relative_accuracy_median;    ///< per lambda
  std::vector<double> coverage_levels;
  std::vector<double> interval_coverage;  ///< per level, pooled over every prediction
  double prognostic_horizon_fraction_median = 0.0;
  double cumulative_relative_accuracy_median = 0.0;
  double convergence_median = 0.0;
  std::vector<RunEvaluation> per_run;
};

/// Generates `runs` trajectories under `true_usage` and tracks each with `model` (whose
/// expected usage is the future the prognoser assumes).
[[nodiscard]] EvaluationSummary EvaluateSynthetic(const PrognoserModel& model,
                                                  const degradation::Usage& true_usage,
                                                  const EvaluationOptions& options);

/// Aggregates per-run results as EvaluateSynthetic does: pass fractions and RA medians per
/// lambda over the evaluated runs, coverage pooled over every prediction, medians of PH, CRA and
/// convergence.
[[nodiscard]] EvaluationSummary AggregateEvaluations(std::vector<RunEvaluation> per_run,
                                                     const MetricOptions& metrics);

/// Calls work(r, data) for every r in [0, runs) on `threads` threads, each thread with its own
/// PrognoserData of `model`; runs are handed out in order, results must be stored by r. The
/// first exception thrown by a run (or by `between_runs`, called before each run on every
/// thread: a cancellation hook) stops the hand-out of further runs and is rethrown after all
/// threads have stopped.
void ForEachRun(const PrognoserModel& model, int runs, int threads,
                const std::function<void(int run, PrognoserData* data)>& work,
                const std::function<void()>& between_runs = {});

/// Median of the values, NaNs dropped (+-inf count in the order); NaN if nothing is left.
[[nodiscard]] double Median(std::vector<double> values);

}  // namespace emaphm::prognostics
