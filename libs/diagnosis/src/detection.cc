#include "emaphm/diagnosis/detection.h"

#include <algorithm>
#include <utility>
#include <cmath>
#include <limits>

#include "emaphm/core/numbers.h"

namespace emaphm::diagnosis {

const char* IndicatorUnit(int i) {
  static const char* const k[kNumIndicators] = {"1", "1", "m", "1", "1"};
  return k[i];
}
bool IndicatorTwoSided(int i) { return i == kIndBias || i == kIndGain; }

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double NormalQuantile(double p) {
  // P. J. Acklam's algorithm: rational approximations in the central and tail regions.
  static const double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,  -2.759285104469687e+02,
                             1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static const double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                             6.680131188771972e+01, -1.328068155288572e+01};
  static const double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                             -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static const double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                             3.754408661907416e+00};
  if (!(p > 0.0 && p < 1.0)) return p <= 0.0 ? -INFINITY : INFINITY;
  const double lo = 0.02425;
  if (p < lo) {
    const double q = std::sqrt(-2.0 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  if (p > 1.0 - lo) return -NormalQuantile(1.0 - p);
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

IndicatorValues ComputeIndicators(const ReducedModelParams& model, const WindowEstimate& e) {
  IndicatorValues v;
  v.value.fill(kNaN);
  v.sigma.fill(kNaN);
  if (e.electrical_identifiable) {
    v.value[kIndWinding] = 3.0 * (1.0 - e.value[kKappa]);
    v.sigma[kIndWinding] = 3.0 * e.sigma[kKappa];
    const double cap = model.TorqueCapacity();
    v.value[kIndFriction] = (e.value[kCoulomb] - model.coulomb) / cap;
    v.sigma[kIndFriction] = e.sigma[kCoulomb] / cap;
  }
  if (e.position_identifiable) {
    v.value[kIndBias] = e.value[kBias];
    v.sigma[kIndBias] = e.sigma[kBias];
    v.value[kIndGain] = e.value[kGain] - 1.0;
    v.sigma[kIndGain] = e.sigma[kGain];
  }
  double r = kNaN;
  for (double x : {e.rms_torque, e.rms_power * e.power_weight, e.rms_position}) {
    if (std::isfinite(x)) r = std::isfinite(r) ? std::max(r, x) : x;
  }
  v.value[kIndResidual] = r;
  v.sigma[kIndResidual] = 0.0;
  return v;
}

bool DetectionOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error != nullptr) *error = m;
    return false;
  };
  if (!(false_alarms_per_hour > 0.0)) return fail("false_alarm_rate must be > 0");
  if (persistence < 1) return fail("persistence must be >= 1");
  if (!(clear_ratio > 0.0 && clear_ratio <= 1.0)) return fail("clear_ratio must be in (0, 1]");
  if (!(max_margin >= 1.0)) return fail("max_margin must be >= 1");
  if (!(common_onset >= 0.0)) return fail("common_onset must be >= 0");
  if (!(friction_change_ratio == 0.0 || friction_change_ratio >= 1.0))
    return fail("friction_change_ratio must be 0 (off) or >= 1");
  for (double h : min_threshold) {
    if (!(h >= 0.0)) return fail("min_threshold must be >= 0");
  }
  return true;
}

Thresholds SetThresholds(const std::array<HealthyStats, kNumIndicators>& stats,
                         const DetectionOptions& options, double window_step_seconds) {
  Thresholds th;
  const double windows_per_hour = 3600.0 / window_step_seconds;
  const double q =
      options.false_alarms_per_hour / (static_cast<double>(kNumIndicators) * windows_per_hour);
  th.window_probability = q;
  th.z = NormalQuantile(1.0 - q);
  const double z2 = NormalQuantile(1.0 - 0.5 * q);
  for (int i = 0; i < kNumIndicators; ++i) {
    const HealthyStats& s = stats[i];
    const double z = IndicatorTwoSided(i) ? z2 : th.z;
    th.mean[i] = i == kIndResidual ? 0.0 : s.mean;
    th.stddev[i] = s.stddev;
    double h = std::max(z * s.stddev, options.max_margin * s.max_abs_deviation);
    if (i == kIndResidual)
      h = std::max(s.mean + z * s.stddev, options.max_margin * s.max_abs_deviation);
    th.h[i] = std::max(h, options.min_threshold[i]);
    th.z_window[i] = i == kIndResidual ? 0.0 : std::max(z, options.max_margin * s.max_abs_z);
  }
  return th;
}

Detector::Detector(Thresholds thresholds, DetectionOptions options)
    : th_(thresholds), opt_(options) {}

bool Detector::CommonOnset(const WindowEstimate& e, const IndicatorValues& v) {
  if (!(opt_.common_onset > 0.0)) return false;
  std::array<bool, 2> exceeds{}, raised{};
  for (int i : {kIndWinding, kIndFriction}) {
    if (!std::isfinite(v.value[i])) continue;  // not identified: the onset is kept
    const double d = v.value[i] - th_.mean[i];
    exceeds[i] = d > th_.h[i];
    raised[i] = d > opt_.clear_ratio * th_.h[i];  // above the level at which an alarm clears
    if (!raised[i]) onset_[i] = kNaN;
    if (raised[i] && !std::isfinite(onset_[i])) onset_[i] = e.t_end;
  }
  return (exceeds[kIndWinding] || exceeds[kIndFriction]) && raised[kIndWinding] &&
         raised[kIndFriction] &&
         std::abs(onset_[kIndWinding] - onset_[kIndFriction]) <= opt_.common_onset &&
         e.t_start < std::max(onset_[kIndWinding], onset_[kIndFriction]);
}

WindowDiagnosis Detector::Step(const ReducedModelParams& model, const WindowEstimate& e) {
  WindowDiagnosis out;
  out.indicators = ComputeIndicators(model, e);
  std::array<bool, kNumIndicators> resolved{};
  const bool common = CommonOnset(e, out.indicators);
  // A friction change inside the window: its friction sigma against the recent windows' median.
  bool friction_change = false;
  {
    const double sf = out.indicators.sigma[kIndFriction];
    if (opt_.friction_change_ratio > 0.0 && std::isfinite(sf)) {
      if (friction_sigma_n_ >= kFrictionSigmaHistory / 2) {
        std::array<double, kFrictionSigmaHistory> v = friction_sigma_;
        const auto mid = v.begin() + friction_sigma_n_ / 2;
        std::nth_element(v.begin(), mid, v.begin() + friction_sigma_n_);
        friction_change = sf > opt_.friction_change_ratio * *mid;
      }
      friction_sigma_[static_cast<std::size_t>(friction_sigma_pos_)] = sf;
      friction_sigma_pos_ = (friction_sigma_pos_ + 1) % kFrictionSigmaHistory;
      friction_sigma_n_ = std::min(friction_sigma_n_ + 1, kFrictionSigmaHistory);
    }
  }
  for (int i = 0; i < kNumIndicators; ++i) {
    const double v = out.indicators.value[i];
    const double sw = out.indicators.sigma[i];
    const bool tested = th_.z_window[i] > 0.0 && std::isfinite(sw) && sw > 0.0;
    // A window whose detection limit z sigma exceeds h (a light load for the winding) cannot
    // show d < h; it still shows an exceedance significant at z sigma in its own window (d > z
    // sigma > h). Otherwise it holds the state and the persistence counts. Only a window at the
    // common level resolves the mode's severity.
    const bool own_level = tested && th_.z_window[i] * sw > th_.h[i];
    resolved[i] = std::isfinite(v) && !own_level;
    if (!std::isfinite(v)) {
      out.alarm[i] = alarm_[i];
      continue;
    }
    const double d = IndicatorTwoSided(i) ? std::abs(v - th_.mean[i]) : v - th_.mean[i];
    const double level = own_level ? th_.z_window[i] * sw : th_.h[i];
    if (own_level) {
      out.exceed[i] = d > level;
      if (!out.exceed[i]) {
        out.alarm[i] = alarm_[i];
        continue;
      }
    } else {
      out.exceed[i] = d > level;  // with z sigma <= h, d > h is also significant at z sigma
    }
    const double evidence = opt_.sequential && th_.z_window[i] > 0.0 ? d / level : 1.0;
    const bool deferred = (common && (i == kIndWinding || i == kIndFriction)) ||
                          (friction_change && i == kIndWinding && !alarm_[kIndWinding]);
    if (deferred) {
      // Deferred: the exceedance counts only if the next deciding window shows it too.
      pending_[i] += out.exceed[i] ? evidence : 0.0;
      out.exceed[i] = false;
      out.alarm[i] = alarm_[i];
      continue;
    }
    double credit = 0.0;
    if (i == kIndWinding || i == kIndFriction) std::swap(credit, pending_[i]);
    const bool low = d < opt_.clear_ratio * th_.h[i];
    above_[i] = out.exceed[i] ? above_[i] + evidence + credit : 0.0;
    below_[i] = low ? below_[i] + 1 : 0;
    if (!alarm_[i] && above_[i] >= static_cast<double>(opt_.persistence)) alarm_[i] = true;
    if (alarm_[i] && below_[i] >= opt_.persistence) alarm_[i] = false;
    out.alarm[i] = alarm_[i];
  }
  out.mode_active[kModeWindingShort] = out.alarm[kIndWinding];
  out.mode_active[kModeBearingWear] = out.alarm[kIndFriction];
  out.mode_active[kModePositionSensor] = out.alarm[kIndBias] || out.alarm[kIndGain];
  out.mode_active[kModeUnknown] =
      out.alarm[kIndResidual] && !out.mode_active[0] && !out.mode_active[1] && !out.mode_active[2];
  auto conf = [&](int i) {
    const double v = out.indicators.value[i];
    if (!std::isfinite(v)) return kNaN;
    const double d = IndicatorTwoSided(i) ? std::abs(v - th_.mean[i]) : v - th_.mean[i];
    const double sw = std::isfinite(out.indicators.sigma[i]) ? out.indicators.sigma[i] : 0.0;
    const double s = std::sqrt(sw * sw + th_.stddev[i] * th_.stddev[i]);
    if (!(s > 0.0)) return d > th_.h[i] ? 1.0 : 0.0;
    const double z = (d - th_.h[i]) / s;
    return z < kConfidenceFloorZ ? 0.0 : NormalCdf(z);
  };
  out.confidence[kModeWindingShort] = conf(kIndWinding);
  out.confidence[kModeBearingWear] = conf(kIndFriction);
  const double cb = conf(kIndBias), cg = conf(kIndGain);
  out.confidence[kModePositionSensor] =
      std::isfinite(cb) && std::isfinite(cg) ? std::max(cb, cg) : kNaN;
  out.confidence[kModeUnknown] = conf(kIndResidual);
  out.severity[kModeWindingShort] = out.indicators.value[kIndWinding] - th_.mean[kIndWinding];
  out.severity_sigma[kModeWindingShort] = out.indicators.sigma[kIndWinding];
  out.severity[kModeBearingWear] = out.indicators.value[kIndFriction] - th_.mean[kIndFriction];
  out.severity_sigma[kModeBearingWear] = out.indicators.sigma[kIndFriction];
  out.severity[kModePositionSensor] = out.indicators.value[kIndBias] - th_.mean[kIndBias];
  out.severity_sigma[kModePositionSensor] = out.indicators.sigma[kIndBias];
  out.severity[kModeUnknown] = out.indicators.value[kIndResidual];
  out.severity_sigma[kModeUnknown] = 0.0;
  out.confidence[kModeDemagnetization] = out.confidence[kModeWindingShort];
  out.severity[kModeDemagnetization] = out.severity[kModeWindingShort] / 3.0;  // 1 - kappa
  out.severity_sigma[kModeDemagnetization] = out.severity_sigma[kModeWindingShort] / 3.0;
  out.severity_resolved = {resolved[kIndWinding], resolved[kIndFriction], resolved[kIndBias],
                           resolved[kIndResidual], resolved[kIndWinding]};
  out.severity_tracked = out.severity;
  out.severity_tracked_sigma = out.severity_sigma;
  for (int m = 0; m < kNumModes; ++m) {
    if (out.mode_active[m]) out.mode_mask |= 1 << m;
  }
  return out;
}

}  // namespace emaphm::diagnosis
