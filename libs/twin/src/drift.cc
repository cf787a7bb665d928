#include "emaphm/twin/drift.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "emaphm/core/error.h"
#include "emaphm/validation/rig_validation.h"
#include "run_list.h"

namespace emaphm::twin {
namespace {

double RmsAbout(const std::vector<double>& y, const std::vector<double>& reference) {
  double s = 0.0;
  for (std::size_t k = 0; k < y.size(); ++k) s += (y[k] - reference[k]) * (y[k] - reference[k]);
  return y.empty() ? 0.0 : std::sqrt(s / static_cast<double>(y.size()));
}

}  // namespace

LinearTrend FitLinearTrend(const std::vector<double>& x, const std::vector<double>& y) {
  EMAPHM_CHECK(x.size() == y.size() && x.size() >= 2, "a trend needs two or more points");
  const double n = static_cast<double>(x.size());
  LinearTrend t;
  for (std::size_t k = 0; k < x.size(); ++k) {
    t.x_mean += x[k] / n;
    t.mean += y[k] / n;
  }
  double sxx = 0.0, sxy = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxx += (x[k] - t.x_mean) * (x[k] - t.x_mean);
    sxy += (x[k] - t.x_mean) * (y[k] - t.mean);
  }
  EMAPHM_CHECK(sxx > 0.0, "a trend needs two distinct abscissae");
  t.slope = sxy / sxx;
  if (x.size() > 2) {
    double ssr = 0.0;
    for (std::size_t k = 0; k < x.size(); ++k) ssr += std::pow(y[k] - t.At(x[k]), 2);
    t.slope_se = std::sqrt(ssr / (n - 2.0) / sxx);
  }
  return t;
}

std::vector<RunDrift> EstimateRunDrift(const std::vector<validation::RigCycle>& cycles,
                                       const std::vector<int>& train_runs,
                                       const std::vector<int>& test_runs) {
  const auto names = validation::CycleFeatureNames();
  const std::vector<std::string> features{"baseline.extension.current.steady",
                                          "baseline.retraction.current.steady"};
  std::vector<std::size_t> index;
  for (const auto& f : features) {
    index.push_back(static_cast<std::size_t>(std::find(names.begin(), names.end(), f) - names.begin()));
    EMAPHM_CHECK(index.back() < names.size(), "steady-current feature missing");
  }
  // (load in 0.1 N, run) -> per-feature sum and count
  std::map<std::pair<long, int>, std::pair<std::vector<double>, int>> sums;
  for (const auto& c : cycles) {
    if (c.condition != "normal" || !(Contains(train_runs, c.run) || Contains(test_runs, c.run))) continue;
    const validation::CycleRecord r = validation::MakeCycleRecord(c);
    auto& [sum, count] = sums[{std::lround(c.load * 10.0), c.run}];
    sum.resize(features.size(), 0.0);
    for (std::size_t f = 0; f < features.size(); ++f) sum[f] += r.features[index[f]];
    ++count;
  }
  std::vector<RunDrift> out;
  for (auto it = sums.begin(); it != sums.end();) {
    const long level = it->first.first;
    auto end = it;
    while (end != sums.end() && end->first.first == level) ++end;
    for (std::size_t f = 0; f < features.size(); ++f) {
      RunDrift d;
      d.load = static_cast<double>(level) / 10.0;
      d.feature = features[f];
      std::vector<double> x, y, test_y, test_trend;
      for (const bool train : {true, false}) {
        for (auto jt = it; jt != end; ++jt) {
          const int run = jt->first.second;
          if (Contains(train_runs, run) != train) continue;
          const double mean = jt->second.first[f] / jt->second.second;
          d.runs.push_back(run);
          d.run_means.push_back(mean);
          (train ? x : test_trend).push_back(run);
          (train ? y : test_y).push_back(mean);
        }
      }
      if (x.size() < 2) {
        throw InputError(fmt::format("run drift: {:g} N has healthy cycles in fewer than two training runs", d.load));
      }
      d.trend = FitLinearTrend(x, y);
      std::vector<double> at_mean(test_y.size(), d.trend.mean);
      for (double& r : test_trend) r = d.trend.At(r);
      d.test_rms_about_mean = RmsAbout(test_y, at_mean);
      d.test_rms_about_trend = RmsAbout(test_y, test_trend);
      out.push_back(std::move(d));
    }
    it = end;
  }
  return out;
}

std::string FormatRunDrift(const std::vector<RunDrift>& drift) {
  std::string out = fmt::format("{:>8} {:<10} | {:<56} | {:>16} | {:>8} {:>8}\n", "load kgf", "movement",
                                "steady current per run [A] (training | test)", "trend A/run",
                                "rms mean", "rms trend");
  for (const auto& d : drift) {
    std::string runs;
    for (std::size_t k = 0; k < d.runs.size(); ++k) runs += fmt::format("{}:{:.3f} ", d.runs[k], d.run_means[k]);
    const bool extension = d.feature.find("extension") != std::string::npos;
    out += fmt::format("{:>8.0f} {:<10} | {:<56} | {:>+8.4f}+-{:<6.4f} | {:>8.4f} {:>8.4f}\n", d.load / 9.80665,
                       extension ? "extension" : "retraction", runs, d.trend.slope, d.trend.slope_se,
                       d.test_rms_about_mean, d.test_rms_about_trend);
  }
  return out;
}

}  // namespace emaphm::twin
