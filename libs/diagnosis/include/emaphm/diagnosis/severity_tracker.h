#pragma once
// The tracked severity (issue 13, seventh round; docs/diagnosis.md §4 "Tracked severity").
//
// Each window sizes a fault on its own data: in a lightly loaded window kappa trades off against
// the Coulomb torque and the estimate scatters by several times its loaded-window sigma (the
// window reports this through its sigma and `severity_resolved`). What a maintainer reads is the
// best estimate of the severity now, given every window so far. Per mode, a scalar Kalman filter
// on a random-walk severity d_k = d_{k-1} + w_k, Var w_k = q^2 Delta t (q the mode's `rate_sigma`,
// the drift the tracker allows per sqrt(s)), measured by each window's estimate y_k with variance
//   R_k = sigma_k^2 * (window.length / window.step):
// consecutive windows overlap, so N of them hold the data of N step/length independent windows
// and their average has c sigma^2 / N variance, c = length / step (the inflation makes the filter's
// variance of a long average that of the data it rests on). A window whose innovation
// nu = y_k - d_{k|k-1} lies outside the gate (nu^2 > g^2 (P + R_k)) is not fused; `reset_after`
// such windows in a row, all on the same side, restart the filter at the last one (x = y,
// P = sigma^2): a step in severity (an onset, a repair) is followed within that many windows, a
// single outlying window is not. Windows with a NaN or negative sigma only advance the time;
// a sigma of exactly 0 marks a bound (a stalled jam's, ModeSeparator), taken as it is.
// The filter runs from the first window, with or without an alarm, so an episode's tracked
// severity starts from its own first windows (the onset is a step: the gate restarts it).

#include <array>
#include <string>

#include "emaphm/diagnosis/detection.h"

namespace emaphm::diagnosis {

struct SeverityTrackingOptions {
  bool enabled = false;  ///< config severity_tracking.enabled (off by default and on board)
  /// [severity unit / sqrt(s)] per mode; 0 or NaN = the mode is not tracked (tracked = window).
  std::array<double, kNumModes> rate_sigma{};
  double gate = 3.0;   ///< innovation gate, in standard deviations of the innovation
  int reset_after = 1;  ///< consecutive gated windows (same sign) that restart the filter
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// One filter per mode over the run's windows (allocation-free per window).
class SeverityTracker {
 public:
  /// `overlap`: window.length / window.step (>= 1).
  SeverityTracker(const SeverityTrackingOptions& options, double window_step, double overlap);
  /// Fuses the window's severities into the tracks and writes d->severity_tracked[_sigma].
  void Apply(WindowDiagnosis* d);

 private:
  struct Track {
    bool started = false;
    double x = 0.0, p = 0.0;
    int gated = 0, gated_sign = 0;
  };
  SeverityTrackingOptions opt_;
  double step_, overlap_;
  std::array<Track, kNumModes> tracks_{};
};

}  // namespace emaphm::diagnosis
