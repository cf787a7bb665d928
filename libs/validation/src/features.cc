#include "emaphm/validation/features.h"

#include <algorithm>
#include <cmath>

#include "emaphm/core/error.h"

namespace emaphm::validation {
namespace {

constexpr const char* kMovements[2] = {"extension", "retraction"};
constexpr const char* kSignals[2] = {"position_error", "current"};
constexpr const char* kBaselineNames[5] = {"overshoot", "settling_time", "steady", "max_deviation",
                                           "std"};

double Mean(const std::vector<double>& x, std::size_t b, std::size_t e) {
  double s = 0.0;
  for (std::size_t k = b; k < e; ++k) s += x[k];
  return e > b ? s / double(e - b) : 0.0;
}

double StdDev(const std::vector<double>& x, std::size_t b, std::size_t e) {
  if (e <= b + 1) return 0.0;
  const double m = Mean(x, b, e);
  double s = 0.0;
  for (std::size_t k = b; k < e; ++k) s += (x[k] - m) * (x[k] - m);
  return std::sqrt(s / double(e - b - 1));
}

}  // namespace

bool FeatureOptions::IsValid(std::string* error) const {
  if (smoothing_window < 1 || smoothing_window % 2 == 0) {
    if (error != nullptr) *error = "smoothing_window must be a positive odd number of samples";
    return false;
  }
  if (!(steady_window > 0.0) || !(settle_sigmas > 0.0)) {
    if (error != nullptr) *error = "steady_window and settle_sigmas must be positive";
    return false;
  }
  if (profile_bins < 1) {
    if (error != nullptr) *error = "profile_bins must be at least 1";
    return false;
  }
  return true;
}

std::vector<std::string> CycleFeatureNames(const FeatureOptions& options) {
  std::vector<std::string> names;
  for (const char* m : kMovements) {
    for (const char* s : kSignals) {
      for (const char* f : kBaselineNames) {
        names.push_back(std::string("baseline.") + m + "." + s + "." + f);
      }
    }
  }
  for (const char* m : kMovements) {
    for (const char* s : kSignals) {
      for (int b = 0; b < options.profile_bins; ++b) {
        names.push_back(std::string("profile.") + m + "." + s + ".bin" + std::to_string(b));
      }
      names.push_back(std::string("profile.") + m + "." + s + ".ripple");
    }
  }
  for (const char* s : kSignals) {
    names.push_back(std::string("profile.dwell.") + s + ".mean");
    names.push_back(std::string("profile.dwell.") + s + ".std");
  }
  for (const std::string& n : RigModelFeatureNames()) names.push_back("model." + n);
  return names;
}

std::vector<FeatureGroup> CycleFeatureGroups(const FeatureOptions& options) {
  std::vector<FeatureGroup> groups;
  for (const std::string& n : CycleFeatureNames(options)) {
    groups.push_back(n.rfind("baseline.", 0) == 0  ? FeatureGroup::kBaseline
                     : n.rfind("profile.", 0) == 0 ? FeatureGroup::kProfile
                                                   : FeatureGroup::kModel);
  }
  return groups;
}

std::vector<double> MovingAverage(const std::vector<double>& x, std::size_t begin, std::size_t end,
                                  int window) {
  const std::ptrdiff_t h = window / 2;
  std::vector<double> y(end - begin);
  for (std::size_t k = begin; k < end; ++k) {
    const std::size_t a =
        std::size_t(std::max<std::ptrdiff_t>(std::ptrdiff_t(begin), std::ptrdiff_t(k) - h));
    const std::size_t b = std::min(end, k + std::size_t(h) + 1);
    y[k - begin] = Mean(x, a, b);
  }
  return y;
}

MovementFeatures BaselineMovementFeatures(const std::vector<double>& x, std::size_t begin,
                                          std::size_t end, double dt,
                                          const FeatureOptions& options) {
  EMAPHM_CHECK(end > begin + 2 && end <= x.size(), "movement range too short");
  MovementFeatures f;
  const std::vector<double> xs = MovingAverage(x, begin, end, options.smoothing_window);
  const std::size_t n = end - begin;
  const std::size_t w = std::min<std::size_t>(
      n, std::max<std::size_t>(2, std::size_t(std::lround(options.steady_window / dt))));
  f.steady = Mean(x, end - w, end);
  std::size_t k_peak = 0;
  for (std::size_t k = 0; k < n; ++k) {
    if (std::abs(xs[k] - f.steady) > std::abs(xs[k_peak] - f.steady)) k_peak = k;
  }
  f.overshoot = xs[k_peak] - f.steady;
  const double band = options.settle_sigmas * StdDev(xs, n - w, n);
  std::size_t settle = n;  // first index after which |xs - steady| <= band
  while (settle > 0 && std::abs(xs[settle - 1] - f.steady) <= band) --settle;
  if (settle >= n) settle = n - 1;
  f.settling_time = double(settle) * dt;
  double max_dev = 0.0;
  for (std::size_t k = begin + settle; k < end; ++k)
    max_dev = std::max(max_dev, std::abs(x[k] - f.steady));
  f.max_deviation = max_dev;
  f.std = StdDev(x, begin + settle, end);
  return f;
}

std::vector<double> ComputeCycleFeatures(const RigCycle& cycle, const CycleSegments& seg,
                                         const FeatureOptions& options) {
  std::string why;
  EMAPHM_CHECK(options.IsValid(&why), why);
  const std::size_t n = cycle.size();
  const double dt = (cycle.time[n - 1] - cycle.time[0]) / double(n - 1);
  std::vector<double> error(n);
  for (std::size_t k = 0; k < n; ++k) error[k] = cycle.set_point[k] - cycle.position[k];
  const std::vector<double>* signals[2] = {&error, &cycle.current};
  const std::size_t ranges[2][2] = {{seg.extension_begin, seg.extension_end},
                                    {seg.retraction_begin, seg.retraction_end}};
  std::vector<double> out;
  for (const auto& r : ranges) {
    for (const auto* s : signals) {
      const MovementFeatures f = BaselineMovementFeatures(*s, r[0], r[1], dt, options);
      out.insert(out.end(), {f.overshoot, f.settling_time, f.steady, f.max_deviation, f.std});
    }
  }
  for (const auto& r : ranges) {
    // Bin by commanded stroke fraction, so extension and retraction bins map to positions.
    double lo = cycle.set_point[r[0]], hi = lo;
    for (std::size_t k = r[0]; k < r[1]; ++k) {
      lo = std::min(lo, cycle.set_point[k]);
      hi = std::max(hi, cycle.set_point[k]);
    }
    for (const auto* s : signals) {
      std::vector<double> sum(std::size_t(options.profile_bins), 0.0), cnt(sum.size(), 0.0);
      for (std::size_t k = r[0]; k < r[1]; ++k) {
        const double u = hi > lo ? (cycle.set_point[k] - lo) / (hi - lo) : 0.0;
        const int b = std::clamp(int(u * options.profile_bins), 0, options.profile_bins - 1);
        sum[std::size_t(b)] += (*s)[k];
        cnt[std::size_t(b)] += 1.0;
      }
      for (std::size_t b = 0; b < sum.size(); ++b)
        out.push_back(cnt[b] > 0 ? sum[b] / cnt[b] : 0.0);
      const std::vector<double> xs = MovingAverage(*s, r[0], r[1], options.smoothing_window);
      double rr = 0.0;
      for (std::size_t k = r[0]; k < r[1]; ++k)
        rr += ((*s)[k] - xs[k - r[0]]) * ((*s)[k] - xs[k - r[0]]);
      out.push_back(std::sqrt(rr / double(r[1] - r[0])));
    }
  }
  for (const auto* s : signals) {
    out.push_back(Mean(*s, seg.dwell_begin, seg.dwell_end));
    out.push_back(StdDev(*s, seg.dwell_begin, seg.dwell_end));
  }
  const std::vector<double> model = RigModelFeatures(FitRigModel(cycle, seg));
  out.insert(out.end(), model.begin(), model.end());
  return out;
}

}  // namespace emaphm::validation
