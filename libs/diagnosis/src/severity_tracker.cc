#include "emaphm/diagnosis/severity_tracker.h"

#include <algorithm>
#include <cmath>

namespace emaphm::diagnosis {

bool SeverityTrackingOptions::IsValid(std::string* error) const {
  auto fail = [&](const char* m) {
    if (error != nullptr) *error = m;
    return false;
  };
  for (double q : rate_sigma) {
    if (q < 0.0) return fail("severity_tracking.rate_sigma must be >= 0");
  }
  if (!(gate > 0.0)) return fail("severity_tracking.gate must be > 0");
  if (reset_after < 1) return fail("severity_tracking.reset_after must be >= 1");
  return true;
}

SeverityTracker::SeverityTracker(const SeverityTrackingOptions& options, double window_step,
                                 double overlap)
    : opt_(options), step_(window_step), overlap_(std::max(1.0, overlap)) {}

void SeverityTracker::Apply(WindowDiagnosis* d) {
  for (int m = 0; m < kNumModes; ++m) {
    const double y = d->severity[m], s = d->severity_sigma[m];
    const double q = opt_.rate_sigma[m];
    if (!opt_.enabled || !(q > 0.0)) {
      d->severity_tracked[m] = y;
      d->severity_tracked_sigma[m] = s;
      continue;
    }
    Track& t = tracks_[m];
    if (t.started) t.p += q * q * step_;
    if (std::isfinite(y) && s == 0.0) {
      t = Track{true, y, 0.0, 0, 0};  // a bound, not an estimate (a stalled jam's): as it is
    } else if (std::isfinite(y) && std::isfinite(s) && s > 0.0) {
      const double r = s * s * overlap_;
      const double nu = y - t.x;
      const int sign = nu > 0.0 ? 1 : -1;
      if (!t.started) {
        t = Track{true, y, s * s, 0, 0};
      } else if (nu * nu > opt_.gate * opt_.gate * (t.p + r)) {
        t.gated = t.gated_sign == sign ? t.gated + 1 : 1;
        t.gated_sign = sign;
        if (t.gated >= opt_.reset_after) t = Track{true, y, s * s, 0, 0};
      } else {
        const double k = t.p / (t.p + r);
        t.x += k * nu;
        t.p *= 1.0 - k;
        t.gated = 0;
        t.gated_sign = 0;
      }
    }
    d->severity_tracked[m] = t.started ? t.x : y;
    d->severity_tracked_sigma[m] = t.started ? std::sqrt(t.p) : s;
  }
}

}  // namespace emaphm::diagnosis
