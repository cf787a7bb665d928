#pragma once
// Run-to-run drift of the rig (docs/twin.md, "Run-to-run drift"): the slow friction state
// between test repetitions, estimated from the healthy training runs only as a linear trend of
// each movement's steady drive current over the run index (a friction that runs in or out with
// accumulated running time), and checked on the held-out runs against the training mean.

#include <string>
#include <vector>

#include "emaphm/validation/cycle.h"

namespace emaphm::twin {

/// Least-squares line y = mean + slope (x - x_mean) through (x_k, y_k), n >= 2 points with at
/// least two distinct x. slope_se = sqrt(SSR / (n - 2) / S_xx) (0 for n = 2).
struct LinearTrend {
  double x_mean = 0.0, mean = 0.0, slope = 0.0, slope_se = 0.0;
  [[nodiscard]] double At(double x) const { return mean + slope * (x - x_mean); }
};
[[nodiscard]] LinearTrend FitLinearTrend(const std::vector<double>& x, const std::vector<double>& y);

/// The drift of one steady-current feature at one load level.
struct RunDrift {
  double load = 0.0;     ///< [N]
  std::string feature;   ///< "baseline.extension.current.steady" or the retraction's
  std::vector<int> runs;          ///< training runs, then test runs
  std::vector<double> run_means;  ///< [A] mean of the feature over each run's healthy cycles
  LinearTrend trend;              ///< over the training runs' means [A per run]
  double test_rms_about_mean = 0.0;   ///< [A] RMS of the test runs' means - training mean
  double test_rms_about_trend = 0.0;  ///< [A] RMS of the test runs' means - the trend there
};

/// Per load level and movement, from the healthy ("normal") cycles. Throws InputError when a
/// level has fewer than two training runs.
[[nodiscard]] std::vector<RunDrift> EstimateRunDrift(const std::vector<validation::RigCycle>& cycles,
                                                     const std::vector<int>& train_runs,
                                                     const std::vector<int>& test_runs);
[[nodiscard]] std::string FormatRunDrift(const std::vector<RunDrift>& drift);

}  // namespace emaphm::twin
