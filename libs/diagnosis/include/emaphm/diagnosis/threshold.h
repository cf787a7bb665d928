#pragma once
// Thresholds learned from healthy data only, on statistics of groups (test runs) that the
// detector did not see: for each distinct group g, a clone of the detector is fitted on the
// healthy rows of the other groups and evaluated on the rows of g. The pooled held-out
// statistics estimate the distribution on a new run, including run-to-run drift, and the
// threshold is their KDE quantile at 1 - false_alarm_rate (kde.h).

#include <vector>

#include <Eigen/Dense>

#include "emaphm/diagnosis/rig_detectors.h"

namespace emaphm::diagnosis {

/// Held-out statistics (rows of x, in order) by leave-one-group-out. Needs >= 2 groups.
[[nodiscard]] Eigen::MatrixXd LeaveOneGroupOutStatistics(const RigDetector& prototype,
                                                         const Eigen::MatrixXd& x,
                                                         const std::vector<double>& load,
                                                         const std::vector<int>& group);

/// Threshold for an expected false-alarm rate `false_alarm_rate` in (0, 1) from healthy
/// statistics: the KDE quantile at 1 - false_alarm_rate.
[[nodiscard]] double ThresholdForFalseAlarmRate(const std::vector<double>& healthy,
                                                double false_alarm_rate);

}  // namespace emaphm::diagnosis
