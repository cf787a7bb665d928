#pragma once
// Detection, isolation and severity from the window estimates.
//
// Indicators (deviation of an estimated parameter from the healthy baseline):
//   winding   d_w = 3 (1 - kappa)                  1 - turns fraction of one shorted phase
//   friction  d_f = (tau_c - tau_c0) / (k_t I_max) extra friction, fraction of torque capacity
//   bias      d_b = bias                  [m]     position-sensor bias
//   gain      d_g = g - 1                          position-sensor gain error
//   residual  d_r = max normalised residual RMS of the three equations (unexplained misfit), the
//             bus-power residual weighted as in the fit (WindowEstimate::power_weight)
// Thresholds h_i are set from healthy windows for a target false-alarm rate (see
// SetThresholds). An indicator exceeds when d_i > h_i (winding, friction, residual: one-sided)
// or |d_i| > h_i (bias, gain), and only in windows where it is identifiable. A parameter
// indicator decides only in windows that resolve its threshold, z_i sigma_i,window <= h_i
// (sigma from the window estimator's covariance, z_i from SetThresholds), so that an exceedance
// is also significant at z_i sigma in its own window; a window whose excitation leaves the
// parameter poorly determined (light load, slow motion) decides nothing and holds the state. An
// alarm is confirmed after `persistence` consecutive exceeding windows and cleared after
// `persistence` consecutive windows below clear_ratio * h_i; non-identifiable windows hold the
// state. Isolation maps alarms to modes: winding -> winding_short, friction -> bearing_wear, bias
// or gain -> position_sensor, residual alone -> unknown. Confidence of a mode:
//   c = Phi((|d| - h) / sqrt(sigma_window^2 + sigma_healthy^2)).

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "emaphm/core/enum_names.h"
#include "emaphm/diagnosis/window_estimator.h"

namespace emaphm::diagnosis {

enum Indicator : int {
  kIndWinding = 0,
  kIndFriction,
  kIndBias,
  kIndGain,
  kIndResidual,
  kNumIndicators
};
constexpr auto EnumNames(Indicator) {
  return std::array{EnumEntry{kIndWinding, "winding"}, EnumEntry{kIndFriction, "friction"},
                    EnumEntry{kIndBias, "bias"}, EnumEntry{kIndGain, "gain"},
                    EnumEntry{kIndResidual, "residual"}};
}
enum Mode : int {
  kModeWindingShort = 0,
  kModeBearingWear,
  kModePositionSensor,
  kModeUnknown,
  /// Set only by the phase-asymmetry isolation of a winding alarm (phase_asymmetry.h).
  kModeDemagnetization,
  /// Set only by the mode separation (mode_separation.h): the play indicator, and a jam.
  kModeBacklash,
  kModeJam,
  kNumModes
};
constexpr auto EnumNames(Mode) {
  return std::array{
      EnumEntry{kModeWindingShort, "winding_short"}, EnumEntry{kModeBearingWear, "bearing_wear"},
      EnumEntry{kModePositionSensor, "position_sensor"}, EnumEntry{kModeUnknown, "unknown"},
      EnumEntry{kModeDemagnetization, "demagnetization"}, EnumEntry{kModeBacklash, "backlash"},
      EnumEntry{kModeJam, "jam"}};
}

/// EnumName of indicator i ("winding", "friction", ...).
[[nodiscard]] inline const char* IndicatorName(int i) { return EnumName(Indicator(i)); }
[[nodiscard]] const char* IndicatorUnit(int i);  ///< "1", or "m" for the bias
/// EnumName of mode m ("winding_short", "bearing_wear", ...).
[[nodiscard]] inline const char* ModeName(int m) { return EnumName(Mode(m)); }
[[nodiscard]] bool IndicatorTwoSided(int i);

/// Indicator values and their one-sigma uncertainty for a window (NaN if not identifiable).
struct IndicatorValues {
  std::array<double, kNumIndicators> value{};
  std::array<double, kNumIndicators> sigma{};
};
[[nodiscard]] IndicatorValues ComputeIndicators(const ReducedModelParams& model,
                                                const WindowEstimate& e);

/// Statistics of an indicator over healthy windows.
struct HealthyStats {
  int windows = 0;
  double mean = 0.0, stddev = 0.0, max_abs_deviation = 0.0;
  /// max |d - mean| / sigma_window over the healthy windows (0: not measured).
  double max_abs_z = 0.0;
};

struct DetectionOptions {
  /// [1/h] target false alarms per hour of operation, all indicators together (config key
  /// detection.false_alarm_rate).
  double false_alarms_per_hour = 0.1;
  int persistence = 2;       ///< consecutive windows to confirm (and to clear)
  double clear_ratio = 0.7;  ///< [1] clear below clear_ratio * h
  double max_margin = 1.25;  ///< [1] h >= max_margin * max healthy |deviation|
  /// Floors of h per indicator (engineering resolution): winding, friction, bias [m], gain,
  /// residual.
  std::array<double, kNumIndicators> min_threshold = {0.02, 0.005, 2e-4, 0.005, 3.0};
  /// [s] Common onset of the winding and friction indicators (0 = off; the window length in the
  /// bundled config). At constant load a window's kappa rests on the contrast between its two
  /// directions of motion, so an abrupt friction step between them reads as a kappa change as
  /// well (and a severe short leaks into the friction estimate). When one indicator exceeds, both
  /// are raised (above clear_ratio * h) and their raised runs began (first raised window ends)
  /// within `common_onset` of each other, the window may still contain the change (it starts
  /// before the later onset): its winding and friction exceedances are deferred, counted toward
  /// persistence only for the indicator that also exceeds in the next window that decides (not
  /// common), and dropped for the other.
  double common_onset = 0.0;
  /// Sequential confirmation (config detection.sequential): an exceeding window of a parameter
  /// indicator adds its normalised exceedance u = d / r (r = h, or z_window sigma in a window that
  /// cannot resolve h; u > 1) instead of 1 to the evidence, and the alarm is confirmed when the
  /// evidence of consecutive exceedances reaches `persistence`: marginal exceedances confirm as
  /// before, a window with d >= persistence * r confirms alone. Off: every exceedance counts 1.
  /// The residual indicator (no window sigma) always counts 1; clearing is unchanged.
  bool sequential = false;
  /// [1] Friction change inside a window (config detection.friction_change_ratio; 0 = off): a
  /// window whose friction sigma exceeds this times the median of the last kFrictionSigmaHistory
  /// windows' carries a friction misfit (a step in the friction inside it inflates the sandwich
  /// covariance), so its kappa is confounded with that step. Until the winding alarm is on, its
  /// winding exceedance is deferred as a common onset's is (counted only if the next window
  /// that is not inflated exceeds too).
  double friction_change_ratio = 0.0;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

struct Thresholds {
  std::array<double, kNumIndicators> h{};       ///< thresholds (on the deviation from mean)
  std::array<double, kNumIndicators> mean{};    ///< healthy mean, subtracted before testing
  std::array<double, kNumIndicators> stddev{};  ///< healthy spread
  double z = 0.0;                               ///< Gaussian quantile used
  /// Per-window significance: where z_window_i sigma_i,window > h_i (the window cannot resolve
  /// h) indicator i exceeds only if d > z_window_i sigma_i,window, and otherwise holds the state
  /// and the persistence counts (0 = always decides against h).
  std::array<double, kNumIndicators> z_window{};
  double window_probability = 0.0;  ///< per-window exceedance probability per indicator
};

/// h_i = max(z sigma_i, max_margin max|d_i - mean_i|, min_threshold_i), with z the normal
/// quantile of the per-window exceedance probability q = false_alarms_per_hour / (K * windows per
/// hour)
/// (halved for two-sided indicators). Persistence is not credited in q because overlapping
/// windows are strongly correlated; it only removes isolated outliers (conservative).
/// Significance thresholds of the parameter indicators: z_window_i = max(z, max_margin
/// max_abs_z_i) (residual: none).
[[nodiscard]] Thresholds SetThresholds(const std::array<HealthyStats, kNumIndicators>& stats,
                                       const DetectionOptions& options, double window_step_seconds);

/// Per-window detection result.
struct WindowDiagnosis {
  IndicatorValues indicators;
  std::array<bool, kNumIndicators> exceed{};
  std::array<bool, kNumIndicators> alarm{};
  std::array<bool, kNumModes> mode_active{};
  std::array<double, kNumModes> confidence{};
  /// winding: 1-n; bearing: fraction; sensor: m; demagnetization: 1 - kappa (flux lost)
  std::array<double, kNumModes> severity{};
  std::array<double, kNumModes> severity_sigma{};
  /// The window resolves mode m's severity: its indicator's window sigma resolves the detection
  /// threshold, z_window sigma <= h (the rule by which a window decides against h; always for
  /// unknown). A window that cannot tell d < h from d > h cannot size the fault to within h
  /// either (a light load, where kappa and the Coulomb torque trade off): its severity is
  /// reported with this flag clear and left out of the detection events' severities.
  std::array<bool, kNumModes> severity_resolved{};
  /// The severity given every window so far (severity_tracker.h; the window's own severity
  /// where tracking is off or the mode is not tracked).
  std::array<double, kNumModes> severity_tracked{};
  std::array<double, kNumModes> severity_tracked_sigma{};
  int mode_mask = 0;       ///< bit m set if mode m active
  int shorted_phase = -1;  ///< 0 a, 1 b, 2 c; -1 none or not identifiable (phase_asymmetry.h)
  bool play_exceed = false;  ///< the play indicator exceeds its threshold (mode_separation.h)
};

/// Persistence state machine over the sequence of windows.
class Detector {
 public:
  Detector(Thresholds thresholds, DetectionOptions options);
  [[nodiscard]] WindowDiagnosis Step(const ReducedModelParams& model, const WindowEstimate& e);
  [[nodiscard]] const Thresholds& thresholds() const { return th_; }

 private:
  [[nodiscard]] bool CommonOnset(const WindowEstimate& e, const IndicatorValues& v);
  Thresholds th_;
  DetectionOptions opt_;
  std::array<double, kNumIndicators> above_{};  ///< evidence of consecutive exceedances
  std::array<int, kNumIndicators> below_{};
  /// [s] end of the first window of the current exceedance of winding and friction (NaN: none).
  std::array<double, 2> pending_{};  ///< deferred evidence of winding and friction
  std::array<double, 2> onset_{std::numeric_limits<double>::quiet_NaN(),
                               std::numeric_limits<double>::quiet_NaN()};
  std::array<bool, kNumIndicators> alarm_{};
  static constexpr int kFrictionSigmaHistory = 16;  ///< windows (4 s at the bundled step)
  std::array<double, kFrictionSigmaHistory> friction_sigma_{};  ///< ring of recent sigmas
  int friction_sigma_n_ = 0, friction_sigma_pos_ = 0;
};

/// Standard normal CDF and its inverse (Acklam's rational approximation, |error| < 1.2e-9).
[[nodiscard]] double NormalCdf(double x);

/// A confidence Phi(z) with z below this (Phi < 1e-9) is reported as 0. Its value would carry no
/// decision, and the tail of erfc goes through libm's exp, whose last bit differs between glibc's
/// x86-64 (FMA) and 32-bit ARM builds: without the floor the generated monitor's outputs would
/// not be bit-identical across platforms (docs/codegen.md).
inline constexpr double kConfidenceFloorZ = -6.0;
[[nodiscard]] double NormalQuantile(double p);

}  // namespace emaphm::diagnosis
