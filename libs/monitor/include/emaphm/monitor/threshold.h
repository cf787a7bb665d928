#pragma once
// Thresholds learned from healthy data only, on statistics of groups (e.g. test runs) that the
// detector did not see: for each distinct group g, a clone of the detector is fitted on the
// healthy rows of the other groups and evaluated on the rows of g. The pooled held-out
// statistics estimate the distribution on a new group, including group-to-group drift, and the
// threshold is their KDE quantile at 1 - p for a false-alarm fraction p (kde.h): the expected
// fraction of healthy rows (observations, not hours) above the threshold.
//
// Several statistics s_j with their own thresholds tau_j combine into one fused statistic
//   f = max_j s_j / tau_j,
// which exceeds 1 exactly when some s_j exceeds its tau_j (and is itself thresholded on held-out
// healthy values to hold the false-alarm fraction of the combination).

#include <Eigen/Dense>
#include <span>
#include <vector>

#include "emaphm/monitor/detectors.h"

namespace emaphm::monitor {

/// Held-out statistics (rows of x, in order) by leave-one-group-out. Needs >= 2 groups.
[[nodiscard]] Eigen::MatrixXd LeaveOneGroupOutStatistics(const FeatureDetector& prototype,
                                                         const Eigen::MatrixXd& x,
                                                         const std::vector<double>& load,
                                                         const std::vector<int>& group);

/// Threshold for an expected false-alarm fraction p in (0, 1) of healthy observations: the KDE
/// quantile of the healthy statistics at 1 - p.
[[nodiscard]] double ThresholdForFalseAlarmFraction(const std::vector<double>& healthy,
                                                    double false_alarm_fraction);

/// f = max_j statistics[j] / thresholds[j] (same sizes, at least one; thresholds > 0).
[[nodiscard]] double FusedStatistic(std::span<const double> statistics,
                                    std::span<const double> thresholds);

}  // namespace emaphm::monitor
