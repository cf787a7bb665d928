#pragma once
// Slow tracking of the driving-quadrant transmission efficiency eta_d from the power-quadrant
// structure of the torque balance, independent of the torque-constant ratio kappa and of the
// Coulomb friction.
//
// In the reduced model (reduced_model.h) the torque-producing current of a moving bin obeys
//   kappa k_t i_eq - J dw - b w - tau_c sgn(w) = G_q s F,   (kappa, J, b, tau_c: latest window)
//   G_q = 1/eta_d in the driving quadrant (s F w > 0),  G_q = eta_b in the back-driven one,
// so within one cell (quadrant x direction of motion) y = kappa k_t i_eq - J dw - b w - tau_c sgn
// is linear in the reflected load s F with slope G_q. The ratio of the back-driven to the driving
// slope, g_b / g_d = eta_b eta_d, does not change with a (constant) error of kappa (a winding
// short scales every quadrant alike) nor of tau_c (a cell intercept), while a lower driving
// efficiency raises only the driving slope. With eta_b from calibration,
//   eta_d = (g_b / g_d) / eta_b.
// kappa and tau_c are the latest window estimates: they remove the part of a fault that varies
// within the weighting horizon (which would otherwise correlate with the load sequence).
// While |kappa - 1| > max_kappa_deviation or |tau_c - tau_c0| > max_friction_deviation tau_cap
// the tracker holds its state: the unit's efficiency is learned while it is near nominal.
// Each cell's slope is an exponentially weighted (time constant T) straight-line fit over the
// past bins; it needs the load to vary within the cell (spread of s F above `min_load_spread`).
// Driving and back-driven slopes are the information-weighted means of their two direction
// cells. The slope variance is the fit's residual variance over the weighted spread, inflated
// by (1 + 2 L) for residuals correlated over L bins.

#include <array>
#include <vector>

#include "emaphm/diagnosis/reduced_model.h"

namespace emaphm::diagnosis {

struct EfficiencyTrackerOptions {
  double time_constant = 60.0;   ///< [s] T of the exponential weighting; 0 = tracking off
  double min_speed = 5.0;        ///< [rad/s] bins slower than this are not used
  double min_load_spread = 0.2;  ///< [N m] weighted standard deviation of s F within a cell
  double min_bins = 200.0;       ///< effective number of bins per cell
  int correlation_bins = 1;      ///< L of the variance inflation
  /// [1] the tracked value is used only once its relative sigma is below this (an imprecise
  /// early value would otherwise be held through a fault that starts soon after).
  double max_relative_sigma = 0.006;
  /// The tracker holds its state (learns nothing) while the latest kappa estimate deviates from
  /// 1 by more than this: the unit's efficiency is learned while the motor is near nominal, not
  /// from the model errors of a severe winding short (single-phase torque ripple, limiting).
  double max_kappa_deviation = 0.015;
  /// ... and while the latest Coulomb estimate exceeds the calibrated one by more than this
  /// fraction of the torque capacity (bearing wear), for the same reason.
  double max_friction_deviation = 0.005;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// Tracker state after a bin.
struct EfficiencyEstimate {
  bool identified = false;  ///< both quadrants have a usable slope
  double value = 0.0;       ///< [1] eta_d
  double sigma = 0.0;       ///< [1] one standard deviation
};

class EfficiencyTracker {
 public:
  EfficiencyTracker(const ReducedModelParams& model, const EfficiencyTrackerOptions& options);
  /// Adds one bin (only electrically valid, moving bins contribute); bin_seconds = bin length.
  /// latest: the latest window estimates (kappa, tau_c, b, J; NominalState(model) before the
  /// first). y = kappa k_t i_eq - J dw - b w - tau_c sgn(w / w_s) with these, so that a fault
  /// changing within the weighting horizon, or a unit's own b and J, do not leak into the
  /// slopes (the ratio itself does not depend on a constant kappa or tau_c).
  void Add(const Bin& b, double bin_seconds, const ModelState& latest);
  [[nodiscard]] EfficiencyEstimate Estimate() const;

 private:
  struct Cell {
    double w = 0.0, w2 = 0.0, x = 0.0, y = 0.0, xx = 0.0, xy = 0.0, yy = 0.0;
  };
  // Slope and its variance of one cell; false if not usable.
  bool Slope(const Cell& c, double* slope, double* var) const;
  ReducedModelParams model_;
  EfficiencyTrackerOptions options_;
  std::array<Cell, 4> cells_{};  ///< [driving?][forward?]
};

}  // namespace emaphm::diagnosis
