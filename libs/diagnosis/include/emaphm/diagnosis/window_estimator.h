#pragma once
// Sliding-window parameter estimation: robust, bounded nonlinear least squares (Ceres) of the
// reduced model's three equations over the bins of one window, with the parameter covariance.
//
// Unknowns p = (kappa, tau_c, b, R_ref, g, bias, J, eta_d). Residuals per bin j
// (reduced_model.h):
//   r_tau,j / (kappa sigma_tau),  r_P,j / sigma_P,  r_x,j / sigma_x
// The torque residual is taken in measured-current units, r_tau / kappa = k_t i_eq - M(p) / kappa
// (M the modelled torque): its scatter (torque ripple and current noise the bins do not
// explain, ~0.03 N m) is in the current, so r_tau itself scales with kappa, and minimising it
// rewarded a smaller kappa (an attenuation bias): on a light load, where the load term that does
// not scale is small, kappa came out 0.12 low at 0 N and 0.05 low at 500 N on a nominal unit
// (tau_c, b and J shrinking with it), now within +-0.006 (docs/diagnosis.md §11).
// minimised as sum rho(r^2) with a Huber (or Cauchy) loss rho, p inside box bounds, plus
// Gaussian prior terms
//   ((R_ref - R_0) / (p_R R_0))^2, ((b - b_0) / p_b)^2, ((J - J_0) / (p_J J_0))^2,
//   ((eta_d - eta_d0) / (p_eta eta_d0))^2   (MAP).
// eta_d enters only the driving-quadrant bins (s F w > 0) while kappa scales every bin, so a unit
// with a low driving efficiency is told apart from a winding short by the back-driven half of
// the motion.
// Covariance: heteroskedasticity- and autocorrelation-consistent (Newey-West) sandwich
//   C = H^-1 S H^-1,  H = sum_k c_e(k) g_k g_k^T + P,
//   S = m/(m-n) [sum_j u_j u_j^T
//                + sum_{l=1..L} (1 - l/(L+1)) sum_j (u_j u_{j+l}^T + u_{j+l} u_j^T)] + P
// with g_k the gradient of residual k, c_e the mean of psi'(r) over the residuals of its
// equation (Huber's M-estimator curvature, floored at 0.1), psi(r) = rho'(r^2) r,
// u_j = sum_{k in bin j} psi(r_k) g_k the score of bin j, P the prior information and
// L = `covariance_lag` bins: the bin residuals are correlated over tens of ms (model error
// follows the motion), which the white-noise s^2 (J^T J)^-1 ignored (it was optimistic by ~2x).
// With `leverage_correction` each sigma is at least the HC3 (leave-one-out) sandwich's: a
// parameter resting on a few high-leverage bins is not reported as better known than those
// bins allow (WindowEstimatorOptions::leverage_correction).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "emaphm/core/enum_names.h"
#include "emaphm/diagnosis/efficiency_tracker.h"
#include "emaphm/diagnosis/reduced_model.h"

namespace emaphm::diagnosis {

/// Standard deviations of the healthy residuals of each equation (from calibration).
struct ResidualScales {
  double torque = 0.01;    ///< [N m]
  double power = 5.0;      ///< [W]
  double position = 1e-4;  ///< [m]
};

/// Robust loss rho of the window fit.
enum class LossKind { kNone, kHuber, kCauchy };
constexpr auto EnumNames(LossKind) {
  return std::array{EnumEntry{LossKind::kNone, "none"}, EnumEntry{LossKind::kHuber, "huber"},
                    EnumEntry{LossKind::kCauchy, "cauchy"}};
}

struct WindowEstimatorOptions {
  LossKind loss = LossKind::kHuber;
  double loss_scale = 2.0;  ///< [1] in units of the residual scale
  int max_iterations = 30;
  bool estimate_viscous = true;
  bool estimate_resistance = true;
  double min_speed = 5.0;             ///< [rad/s] a bin "moves" above this mean speed
  double min_moving_fraction = 0.3;   ///< [1] of the electrically valid bins
  double min_valid_fraction = 0.5;    ///< [1] electrically valid bins (not current-limited)
  double min_position_range = 0.002;  ///< [m] of the encoder-derived position in the window
  double max_kappa_sigma = 0.05;      ///< [1] beyond this the window is not identifiable
  /// Both directions of motion are needed to separate Coulomb friction from the load: each
  /// direction must hold at least this fraction of the moving bins.
  double min_direction_fraction = 0.15;
  /// Gaussian priors (MAP regularisation) of the weakly observable parameters around their
  /// calibrated values: R_ref with relative sigma, b with absolute sigma [N m s/rad].
  double prior_resistance = 0.2;
  double prior_viscous = 5e-5;
  /// Relative sigma of the inertia prior: J is estimated per window because a few % of
  /// unit-to-unit inertia difference, times the acceleration torque, otherwise biases kappa.
  double prior_inertia = 0.04;
  /// Relative sigma of the prior of the driving-quadrant efficiency eta_d around its calibrated
  /// value when no tracked value is given (0 = held at the calibrated value). Within one window
  /// at constant load eta_d, kappa and tau_c are not separable (two quadrant equations, three
  /// unknowns), so by default eta_d comes from the slow quadrant tracker (efficiency_tracker.h)
  /// and enters as a prior of its tracked value and sigma.
  double prior_efficiency_drive = 0.0;
  /// [1] relative floor of the tracked eta_d prior's sigma.
  double min_sigma_efficiency_drive = 0.002;
  /// Bartlett bandwidth L [bins] of the autocorrelation-consistent covariance (0 = white).
  int covariance_lag = 10;
  /// Leverage floor of the covariance (config estimator.leverage_correction): each parameter's
  /// sigma is at least that of the HC3 sandwich, whose bin scores are the residual scores
  /// psi_k g_k rescaled by 1 / (1 - h_k), h_k = c_e g_k^T H^-1 g_k the residual's leverage (the
  /// linearised leave-one-out jackknife). On a light load a window's kappa can rest on two or
  /// three bins (the load-cell transients after a reversal); there the fitted residuals are
  /// shrunk by (1 - h) and the Bartlett cross terms of the neighbouring bins cancel, and the
  /// autocorrelation-consistent sigma alone was a third of the scatter (docs/diagnosis.md §3).
  bool leverage_correction = false;
  /// Weight of the power equation relative to its healthy residual scale (its model error
  /// grows with the fault: the bus power also carries inverter and ripple effects that the
  /// averaged model omits, so by default it informs R_ref more than kappa).
  double power_weight = 0.1;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// Window flags (bit mask).
enum WindowFlag : uint32_t {
  kFlagCurrentLimited = 1u << 0,         ///< some samples current-limited (excluded)
  kFlagLowExcitation = 1u << 1,          ///< motor/torque parameters not identifiable
  kFlagPositionLowExcitation = 1u << 2,  ///< sensor gain/bias not identifiable
  kFlagNotConverged = 1u << 3,           ///< solver did not converge
  kFlagInsufficientData = 1u << 4,       ///< too few valid bins (e.g. mostly current-limited)
  kFlagRippleAliased = 1u << 5,          ///< some bins excluded: commutation ripple aliased (Bin)
  /// The estimate is of an extended window (WindowOptions::extend): the window of `length`
  /// ending here did not identify the motor parameters, a 2x or 4x longer one did.
  kFlagExtended = 1u << 6,
};

/// Index of each unknown in the estimate vectors.
enum ParamIndex : int {
  kKappa = 0,
  kCoulomb,
  kViscous,
  kResistance,
  kGain,
  kBias,
  kInertia,
  kEfficiencyDrive,
  kNumParams
};
/// Name of each unknown in the diagnosis's own namespace, "diag.estimate.<name>" (the output
/// channel of its window estimate): lumped quantities of the reduced model, not parameters of
/// the simulator's table.
[[nodiscard]] const char* ParamName(int index);
[[nodiscard]] const char* ParamUnit(int index);
/// What the unknown is ("torque-constant ratio kappa = k_t,eff / k_t", ...).
[[nodiscard]] const char* ParamDescription(int index);

struct WindowEstimate {
  double t_start = 0.0, t_end = 0.0;  ///< [s]
  int bins = 0, electrical_bins = 0;
  double limited_fraction = 0.0;  ///< [1] of samples current-limited
  uint32_t flags = 0;
  bool electrical_identifiable = false;
  bool position_identifiable = false;
  std::array<double, kNumParams> value{};  ///< NaN where not identifiable
  std::array<double, kNumParams> sigma{};  ///< [same units] one standard deviation
  std::array<double, kNumParams * kNumParams> covariance{};
  double rms_torque = 0.0, rms_power = 0.0, rms_position = 0.0;  ///< [1] normalised
  /// [1] weight of the bus-power equation in the fit (EstimatorOptions::power_weight): the
  /// residual indicator takes the power residual with the weight the estimator gave it.
  double power_weight = 1.0;
  /// Prior of eta_d used by this window (the tracked value, or the calibrated one) [1];
  /// sigma 0 = held fixed.
  double efficiency_prior = 0.0, efficiency_prior_sigma = 0.0;
  int iterations = 0;
  [[nodiscard]] ModelState State() const;
};

/// Estimates one window of bins: checks the excitation (which parameter groups are
/// identifiable), solves the robust MAP problem over the free parameters, then forms the
/// covariance. Deterministic (single-threaded solver). Allocates per call (the Ceres problem,
/// residual lists, covariance matrices). `efficiency` (optional): the tracked driving
/// efficiency, used as the prior of eta_d.
[[nodiscard]] WindowEstimate EstimateWindow(const ReducedModelParams& model,
                                            const ResidualScales& scales,
                                            const WindowEstimatorOptions& options,
                                            const std::vector<Bin>& bins, double limited_fraction,
                                            const EfficiencyEstimate* efficiency = nullptr);

}  // namespace emaphm::diagnosis
