#pragma once
// Separation of backlash and a partial jam from the modes whose indicators they move (issue 13,
// sixth round; docs/diagnosis.md §4 "Backlash and jam"). Applied to each window's diagnosis after
// the detector and the winding isolation, like WindingIsolator; it changes only the isolation
// (which mode an alarm is reported as), never raises an alarm of its own except `backlash` from
// the play indicator below.
//
// Backlash. With a total free play b in the drivetrain the nut rests on the flank the nut force
// pushes it against (the simulator's dead zone, ema/blocks.h DrivetrainForce), so
//   x_LVDT - (s theta + x_0 - c F) = bias + (g - 1) x_enc - (b / 2) sgn F      (|F| >= F_min)
// (F the load-cell force, + = compression; bins below F_min are left out, and at a light load the
// ram's inertia m a can still put the nut on the other flank: docs/diagnosis.md §11 sixth round). Per window, least squares of y = x_LVDT - x_enc on [1, x_enc - mean,
// -sgn(F) / 2] over the bins with |F| >= min_force gives the play b (FlankPlay) with its sigma; a
// constant bias or a gain error gives b = 0 exactly. The play is observable only when the load
// reverses within the window (both flanks loaded, >= min_flank_bins each): the lost-motion
// check of libs/prognostics. Under a one-sided load the play is a constant offset -(b/2) sgn F,
// the same signals as a position-sensor bias of that sign: a bias alarm whose sign is the one
// lost motion on the loaded flank would give, in a window whose load does not reverse, is
// reported as the ambiguity group {position_sensor, backlash} (both modes active), one of the
// other sign stays position_sensor alone (backlash cannot produce it).
//
// Jam. A seizure at the nut is a Coulomb force there, reflected to the motor as
// s F_j / eta_d (driving) or s F_j eta_b (back-driven): the window fit's Coulomb torque rises by
// 0.5-2 N m for 2-8 kN, beyond what bearing wear is taken to reach (`jam_friction`, a fraction
// of the torque capacity, above the bearing-wear range the diagnosis sizes). While the friction
// alarm of such an episode holds, the episode is `jam`: its bearing_wear, and the winding_short /
// demagnetization / unknown alarms the jam's quadrant-dependent torque and the current limit it
// drives produce, are not reported as those modes.

#include <cstddef>
#include <limits>
#include <string>

#include "emaphm/diagnosis/detection.h"
#include "emaphm/diagnosis/reduced_model.h"

namespace emaphm::diagnosis {

struct SeparationOptions {
  bool backlash = false;  ///< config separation.backlash: the play indicator and the sign rule
  bool jam = false;       ///< config separation.jam
  double min_force = 500.0;  ///< [N] bins with |F| below it are left out of the play fit
  int min_flank_bins = 10;   ///< bins needed on each flank for the play to be observable
  /// [m] floor of the play threshold (engineering resolution, as detection.min_threshold).
  double min_play = 1e-4;
  /// [1] of the torque capacity: a friction episode whose indicator exceeds this is a jam.
  double jam_friction = 0.12;
  /// [1] of the torque capacity: the largest bearing wear the design model declares
  /// (ema-generic.yaml, motor.bearing_wear severity_range [0.02, 0.3]). A jam episode whose
  /// friction is never significantly above it (f - z sigma <= bearing_wear_max in every window)
  /// is reported as the group {bearing_wear, jam}: by the friction's size alone the two cannot
  /// be told apart there; beyond it, jam alone.
  double bearing_wear_max = 0.3;
  /// [s] a winding alarm raised within this of a deciding window that read kappa significantly
  /// above 1 (d_w < -h_w) is not a winding fault (unknown): a force at the nut read by windows
  /// moving mostly one way changes kappa with the sign of the direction.
  double kappa_memory = 5.0;
  /// A stalled jam (one beyond the drive's torque): windows whose bins are current-limited with
  /// the motor below `stall_speed` for at least `stall_fraction` of the window, while the load
  /// and the calibrated friction explain less than (1 - jam_friction) of the torque capacity,
  /// raise `jam` (persistence as the detector's). No equation can be fitted there (every bin is
  /// current-limited), so without this rule a full jam raised nothing (docs/diagnosis.md §4).
  double stall_fraction = 0.5;  ///< [1] of the window's bins; 0 = off
  double stall_speed = 5.0;     ///< [rad/s]
  /// [s] a stall that begins this soon after a residual alarm is `unknown`, not `jam`: a
  /// commutation fault (a resolver's angle error) stalls the motor at its limit too, after its
  /// electrical misfit has raised the residual alarm; a jam stalls a motor that fitted well.
  double stall_residual_memory = 5.0;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// The window's play estimate (NaN when not observable) and which flank its loaded bins are on.
struct FlankPlay {
  double play = std::numeric_limits<double>::quiet_NaN();   ///< [m] b
  double sigma = std::numeric_limits<double>::quiet_NaN();  ///< [m]
  int bins_compression = 0, bins_tension = 0;  ///< bins with F >= F_min, F <= -F_min
  /// [m] mean of x_LVDT - x_enc over the window's last kEndBins bins: the offset the window ends
  /// with (a window straddling a step fits a bias and gain between the two levels).
  double end_offset = std::numeric_limits<double>::quiet_NaN();
  static constexpr int kEndBins = 10;
  /// The window's stall evidence (EstimateStall): the fraction of its bins current-limited with
  /// |omega| < stall_speed, and over those bins the mean of the torque capacity's share the load
  /// and the calibrated Coulomb friction leave unexplained, 1 - (r |F| / eta_d + tau_c) / tau_cap
  /// (NaN without stalled bins): a lower bound of a jam's friction as a fraction of capacity.
  double stall_fraction = 0.0;
  double stall_excess = std::numeric_limits<double>::quiet_NaN();
  double stall_excess_sigma = std::numeric_limits<double>::quiet_NaN();  ///< sd over the bins
  /// +1: at least `min_bins` bins in compression and fewer in tension (a few bins of the other
  /// sign are transients: impacts, the load actuator's response to a step), -1 the other way
  /// round, 0: both flanks loaded, or neither.
  [[nodiscard]] int LoadedFlank(int min_bins) const {
    if (bins_compression >= min_bins && bins_tension < min_bins) return 1;
    if (bins_tension >= min_bins && bins_compression < min_bins) return -1;
    return 0;
  }
};

/// A current-limited bin's share of the torque capacity that its load (taken as wholly opposing)
/// and the calibrated Coulomb friction leave unexplained: 1 - (r |F| / eta_d + tau_c) / tau_cap.
[[nodiscard]] double StallExcess(const ReducedModelParams& model, double force);

/// A stall window: at least `stall_fraction` (> 0) of its bins stalled, their mean excess beyond
/// `jam_friction` (NaN excess: no stalled bin).
[[nodiscard]] bool IsStallWindow(double fraction, double excess, const SeparationOptions& o);

/// The stalled-jam episode over windows (ModeSeparator, and OnboardMonitor over its checks):
/// `persistence` stall windows confirm it, `persistence` windows that identify the model without
/// a stall end it; it is `unknown` when it begins within `residual_windows` of a residual alarm;
/// `peak` is the episode's largest excess.
struct StallEpisode {
  int above = 0, below = 0, since_residual = 1 << 30;
  bool active = false, unknown = false;
  double peak = 0.0;
  void Update(bool stall_window, bool identified, bool residual_alarm, double excess,
              int persistence, int residual_windows);
};

/// Fills play's stall_fraction and stall_excess from `n` bins of one window.
void EstimateStall(const Bin* bins, std::size_t n, const ReducedModelParams& model,
                   const SeparationOptions& options, FlankPlay* play);

/// Fits the flank model above to `n` bins of one window. The play is observable when each flank
/// holds at least options.min_flank_bins bins; sigma from the residual variance with an AR(1)
/// effective sample size (bin residuals are correlated along the motion).
[[nodiscard]] FlankPlay EstimateFlankPlay(const Bin* bins, std::size_t n,
                                          const ReducedModelParams& model,
                                          const SeparationOptions& options);

/// Per-run state of the separation rules (persistence like the detector's).
class ModeSeparator {
 public:
  /// `thresholds`: the detector's (the bias mean and z are taken from it).
  /// `overlap`: window length / step. The jam-alone decision then waits for the windows that
  /// start after the end of the first jam window (0: no wait).
  ModeSeparator(const Thresholds& thresholds, const SeparationOptions& options,
                const DetectionOptions& detection, double window_step, double overlap = 0.0);
  /// Rewrites d's modes (mode_active, mode_mask, confidence and severity of backlash and jam).
  void Apply(const FlankPlay& play, WindowDiagnosis* d);
  [[nodiscard]] double play_threshold() const { return h_play_; }

 private:
  void ApplyBacklash(const FlankPlay& play, WindowDiagnosis* d);
  void ApplyJam(const FlankPlay& play, WindowDiagnosis* d);
  void ApplyPositionMisfit(const FlankPlay& play, WindowDiagnosis* d);
  Thresholds th_;
  SeparationOptions opt_;
  DetectionOptions det_;
  double h_play_ = 0.0;
  double window_step_ = 1.0;     ///< [s]
  int since_kappa_high_ = 1 << 30;  ///< windows since the last kappa significantly above 1
  int play_above_ = 0, play_below_ = 0;
  bool backlash_ = false, jam_ = false;
  double jam_peak_ = 0.0;  ///< largest lower bound f - z sigma of the current jam episode
  int jam_age_ = 0;        ///< windows since the episode became a jam
  int overlap_ = 0;        ///< windows per window length (0: no wait)
  StallEpisode stall_;       ///< the stalled-jam episode (EstimateStall)
  int residual_windows_ = 0;  ///< stall_residual_memory in windows
  bool ambiguous_ = false;   ///< this position-sensor episode is lost motion or a bias
  bool kappa_high_ = false;  ///< this winding episode read kappa significantly above 1
};

}  // namespace emaphm::diagnosis
