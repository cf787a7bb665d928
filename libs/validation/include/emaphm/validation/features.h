#pragma once
// Per-cycle features of a rig cycle (see docs/validation-cranfield.md for definitions).
//
// Three groups, each a fixed, named list:
//  * "baseline" (20): the published data-driven baseline. For each movement (extension,
//    retraction) and each signal (position error e = set_point - position [m], current [A]):
//      steady   = mean of the raw signal over the last `steady_window` s of the movement
//      overshoot= xs(k*) - steady, k* = argmax |xs - steady| (xs = centred moving average)
//      settling = time from the movement start after which |xs - steady| <= band for good,
//                 band = settle_sigmas * std(xs over the steady window)
//      max_dev  = max |x - steady| after settling;  std = standard deviation after settling
//  * "profile" (4 (profile_bins + 1) + 4; 40 by default): per movement and signal, means in
//    `profile_bins` equal bins of the commanded stroke; RMS of x - xs (ripple) per movement and
//    signal; dwell mean and standard deviation of current and position error.
//  * "model" (20): parameters and residuals of the reduced-order rig model fitted to the cycle
//    alone (rig_model.h).

#include <string>
#include <vector>

#include "emaphm/validation/cycle.h"
#include "emaphm/validation/rig_model.h"

namespace emaphm::validation {

struct FeatureOptions {
  int smoothing_window = 5;    ///< samples of the centred moving average (odd)
  double steady_window = 3.2;  ///< [s] end-of-movement window for the steady value
  double settle_sigmas = 3.0;  ///< settling band in standard deviations of xs
  int profile_bins = 8;        ///< stroke bins per movement for the profile features
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// Feature group of a feature name.
enum class FeatureGroup { kBaseline, kProfile, kModel };

/// Names of all features in the order ComputeCycleFeatures writes them.
[[nodiscard]] std::vector<std::string> CycleFeatureNames(const FeatureOptions& options = {});
[[nodiscard]] std::vector<FeatureGroup> CycleFeatureGroups(const FeatureOptions& options = {});

/// All features of a segmented cycle (size = CycleFeatureNames().size()).
[[nodiscard]] std::vector<double> ComputeCycleFeatures(const RigCycle& cycle,
                                                       const CycleSegments& segments,
                                                       const FeatureOptions& options = {});

/// The five baseline features of one movement signal x[begin, end) sampled every dt.
struct MovementFeatures {
  double overshoot = 0.0, settling_time = 0.0, steady = 0.0, max_deviation = 0.0, std = 0.0;
};
[[nodiscard]] MovementFeatures BaselineMovementFeatures(const std::vector<double>& x,
                                                        std::size_t begin, std::size_t end,
                                                        double dt, const FeatureOptions& options);

/// Centred moving average with `window` samples (shrinks at the ends).
[[nodiscard]] std::vector<double> MovingAverage(const std::vector<double>& x, std::size_t begin,
                                                std::size_t end, int window);

}  // namespace emaphm::validation
