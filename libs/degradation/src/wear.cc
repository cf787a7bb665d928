#include "emaphm/degradation/wear.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>

namespace emaphm::degradation {

bool WearParams::IsValid(std::string* error) const {
  auto fail = [error](const std::string& m) {
    if (error != nullptr) *error = m;
    return false;
  };
  auto finite_nonneg = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!finite_nonneg(wear_coefficient)) return fail("wear_coefficient must be >= 0");
  if (!(hardness > 0.0) || !std::isfinite(hardness)) return fail("hardness must be > 0 Pa");
  if (!finite_nonneg(sliding_ratio)) return fail("sliding_ratio must be >= 0");
  if (!(severity_per_volume > 0.0) || !std::isfinite(severity_per_volume)) {
    return fail("severity_per_volume must be > 0");
  }
  if (!finite_nonneg(feedback_severity)) {
    return fail("feedback_severity must be >= 0 (0 = no feedback)");
  }
  if (!(coefficient_scatter >= 0.0 && coefficient_scatter < 5.0)) {
    return fail(fmt::format("coefficient_scatter must be in [0, 5) (got {})", coefficient_scatter));
  }
  if (!finite_nonneg(rate_volatility)) return fail("rate_volatility must be >= 0");
  if (error != nullptr) error->clear();
  return true;
}

WearParams BearingWearDefaults() { return WearParams{}; }

WearParams ScrewWearDefaults() {
  WearParams p;
  p.wear_coefficient = 1.0e-8;
  p.hardness = 7.0e9;
  p.sliding_ratio = 0.5;
  p.severity_per_volume = 1.876e4;
  p.feedback_severity = 50.0e-6;
  p.coefficient_scatter = 0.5;
  return p;
}

double WearVolumeRate(const WearParams& p, double power, double scale) {
  return scale * p.wear_coefficient * p.sliding_ratio * std::abs(power) / p.hardness;
}

double WearDerivative(const WearParams& p, double volume, double power, double scale) {
  const double a = WearVolumeRate(p, power, scale);
  if (p.feedback_severity <= 0.0) return a;
  return a * (1.0 + p.severity_per_volume * volume / p.feedback_severity);
}

double AdvanceWear(const WearParams& p, double volume, double power, double scale, double dt) {
  const double a = WearVolumeRate(p, power, scale);
  if (p.feedback_severity <= 0.0) return volume + a * dt;
  const double vc = p.feedback_severity / p.severity_per_volume;
  return volume + (volume + vc) * std::expm1(a * dt / vc);
}

double WearTimeToSeverity(const WearParams& p, double volume, double power, double scale,
                          double threshold) {
  const double v_th = threshold / p.severity_per_volume;
  if (volume >= v_th) return 0.0;
  const double a = WearVolumeRate(p, power, scale);
  if (!(a > 0.0)) return std::numeric_limits<double>::infinity();
  if (p.feedback_severity <= 0.0) return (v_th - volume) / a;
  const double vc = p.feedback_severity / p.severity_per_volume;
  return vc / a * std::log1p((v_th - volume) / (volume + vc));
}

}  // namespace emaphm::degradation
