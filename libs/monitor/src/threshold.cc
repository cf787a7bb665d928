#include "emaphm/monitor/threshold.h"

#include <algorithm>
#include <limits>
#include <set>

#include "emaphm/core/error.h"
#include "emaphm/monitor/kde.h"

namespace emaphm::monitor {

Eigen::MatrixXd LeaveOneGroupOutStatistics(const FeatureDetector& prototype,
                                           const Eigen::MatrixXd& x,
                                           const std::vector<double>& load,
                                           const std::vector<int>& group) {
  EMAPHM_CHECK(std::size_t(x.rows()) == group.size() && group.size() == load.size(),
               "one group and load per row");
  const std::set<int> groups(group.begin(), group.end());
  EMAPHM_CHECK(groups.size() >= 2, "leave-one-group-out needs at least 2 groups");
  Eigen::MatrixXd out(x.rows(), Eigen::Index(prototype.statistic_names().size()));
  for (int g : groups) {
    std::vector<int> train_rows, test_rows;
    for (std::size_t i = 0; i < group.size(); ++i)
      (group[i] == g ? test_rows : train_rows).push_back(int(i));
    std::vector<double> train_load, test_load;
    for (int i : train_rows) train_load.push_back(load[std::size_t(i)]);
    for (int i : test_rows) test_load.push_back(load[std::size_t(i)]);
    auto det = prototype.Clone();
    det->Fit(x(train_rows, Eigen::all), train_load);
    const Eigen::MatrixXd s = det->Evaluate(x(test_rows, Eigen::all), test_load);
    for (std::size_t r = 0; r < test_rows.size(); ++r)
      out.row(test_rows[r]) = s.row(Eigen::Index(r));
  }
  return out;
}

double ThresholdForFalseAlarmFraction(const std::vector<double>& healthy,
                                      double false_alarm_fraction) {
  EMAPHM_CHECK(false_alarm_fraction > 0.0 && false_alarm_fraction < 1.0,
               "false-alarm fraction in (0, 1)");
  return KdeThreshold(healthy, 1.0 - false_alarm_fraction);
}

double FusedStatistic(std::span<const double> statistics, std::span<const double> thresholds) {
  EMAPHM_CHECK(!statistics.empty() && statistics.size() == thresholds.size(),
               "one threshold per statistic");
  double f = -std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < statistics.size(); ++j) {
    f = std::max(f, statistics[j] / thresholds[j]);
  }
  return f;
}

}  // namespace emaphm::monitor
