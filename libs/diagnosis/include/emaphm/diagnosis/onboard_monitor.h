#pragma once
// The on-board (embeddable) path of the diagnosis: one object that takes one sample of the
// sensor channels at a time, allocates nothing after construction, and gives the indicators,
// detections, isolated mode and severities with sigma. It is the reference that the generated C
// monitor (libs/codegen, docs/codegen.md) is proven equal to, sample by sample.
//
// Per sample k (SI units):
//   reduced signals   i_eq, sum i^2, P = V_bus I_bus as in ExtractSamples (reduced_model.h)
//   homing            x_0 = mean(x_meas - s theta) over the first `homing_time` seconds
//                     (position_reference: run_start); nothing else runs meanwhile
//   recursive         RecursiveEstimator::Update (recursive_estimator.h) on every later sample
//   bin averaging     means over `bin_samples` samples; bin speed w_j = (theta_j - theta_j-1) /
//                     (t_j - t_j-1) between bin-end samples, dw_j = (w_j - w_j-1) / (t_j - t_j-1)
//   residuals         r/sigma of the three equations on the bin means with the recursive state
//                     (kappa, tau_c0 + d_tau_c, g, bias); torque only if the bin is not
//                     current-limited and |w| > min_speed, power only if not limited
//   checks            every `step_bins` bins: residual RMS per equation over the last
//                     `window_blocks` checks, then Detector::Step (detection.h) on the recursive
//                     estimate: electrical indicators identifiable when sigma_kappa <=
//                     max_kappa_sigma, position ones when sigma_g <= initial_sigma_gain / 2,
//                     and none (nor the residual) during the first 2 forgetting_time of the
//                     estimator (its start-up transient from the prior: settle_time).
// Samples with a non-finite value are skipped and counted. The windowed nonlinear least squares,
// the efficiency tracker and the episode bookkeeping stay on the ground side (diagnosis.h).

#include <array>
#include <cstddef>
#include <string>

#include "emaphm/core/time_series.h"
#include "emaphm/diagnosis/config.h"
#include "emaphm/diagnosis/detection.h"
#include "emaphm/diagnosis/diagnosis.h"
#include "emaphm/diagnosis/recursive_estimator.h"

namespace emaphm::diagnosis {

/// Everything the monitor needs, fixed at build time (the constants the generator bakes in).
struct OnboardModel {
  ReducedModelParams model;  ///< calibrated; position_offset is used when homing_time == 0
  ResidualScales scales;
  RecursiveEstimatorOptions recursive;
  Thresholds thresholds;
  DetectionOptions detection;
  CurrentMethod current_method = CurrentMethod::kAngle;
  BackEmfShape back_emf = BackEmfShape::kTrapezoidal;
  int pole_pairs = 4;
  double angle_offset = 0.0;      ///< [rad]
  double homing_time = 1.0;       ///< [s] run-start position reference span (0 = calibration's x_0)
  double max_kappa_sigma = 0.05;  ///< [1] electrical identifiability limit
  /// [1] weight of the bus-power residual in the residual indicator (the fit's power_weight,
  /// as the calibration's residual threshold was formed with it).
  double power_weight = 1.0;
  double settle_time = 4.0;       ///< [s] no indicator this long after homing (2 forgetting_time)
  double sample_rate = 1000.0;    ///< [Hz] nominal, sets the layout below
  int bin_samples = 10;           ///< samples per bin
  int step_bins = 25;             ///< bins per check
  int window_blocks = 4;          ///< checks per residual window (window.length / window.step)
  /// The stalled-jam rule of ModeSeparator (mode_separation.h) over the last window_blocks
  /// checks' bins: the config's separation options (stall_fraction, stall_speed, jam_friction,
  /// bearing_wear_max); stall_fraction 0 = off, as it is when separation.jam is off.
  SeparationOptions separation = [] {
    SeparationOptions o;
    o.stall_fraction = 0.0;
    return o;
  }();
  int stall_residual_checks = 20;    ///< stall_residual_memory in checks
};

/// The monitor model of a calibrated configuration at a nominal sample rate [Hz]. Throws
/// InputError naming the config key when the configuration has no embeddable form
/// (recursive.enabled false; window.length not a whole number of window.step at this rate).
[[nodiscard]] OnboardModel MakeOnboardModel(const DiagnosisConfig& config,
                                            const Calibration& calibration, double sample_rate);

/// One sample of the sensor channels, SI units (the config's SignalNames, in order).
struct MonitorSample {
  double t = 0.0;                         ///< [s]
  double ram_position = 0.0;              ///< [m]
  double motor_angle = 0.0;               ///< [rad]
  std::array<double, 3> phase_current{};  ///< [A]
  double bus_voltage = 0.0;               ///< [V]
  double bus_current = 0.0;               ///< [A]
  double winding_temperature = 0.0;       ///< [K]
  double load_force = 0.0;                ///< [N]
  double current_command = 0.0;           ///< [A]
  double current_limited = 0.0;           ///< [1] > 0.5 while the drive limits
};

/// Sample k of a run holding the channels `names` (current_limited 0 when the run has none).
/// Throws when another channel is missing.
[[nodiscard]] MonitorSample MonitorSampleAt(const TimeSeries& ts, const SignalNames& names,
                                            std::size_t k);

/// The monitor's outputs after a sample; all but `updated` hold their values between checks.
struct MonitorOutput {
  bool updated = false;  ///< a check ran at this sample
  std::size_t checks = 0;
  WindowDiagnosis diagnosis;  ///< indicators, exceedances, alarms, modes, severities with sigma
  int isolated_mode = -1;     ///< active mode of highest confidence (lowest index on ties), -1
  std::array<double, kRlsNumParams> theta{};  ///< recursive estimate (kappa, d_tau_c, g, bias)
  std::array<double, kRlsNumParams> sigma{};
};

class OnboardMonitor {
 public:
  explicit OnboardMonitor(const OnboardModel& model);
  /// Processes the next sample (time strictly increasing). Allocation-free.
  const MonitorOutput& Step(const MonitorSample& s);
  [[nodiscard]] const MonitorOutput& output() const { return out_; }
  [[nodiscard]] std::size_t skipped() const { return skipped_; }
  [[nodiscard]] const OnboardModel& model() const { return m_; }

 private:
  void Bin();
  void Check(double t);

  OnboardModel m_;
  ReducedModelParams model_;  // with the homed x_0
  RecursiveEstimator rls_;
  Detector detector_;
  SampleData pair_;  // previous and current reduced sample, as RecursiveEstimator reads them
  MonitorOutput out_;
  std::size_t skipped_ = 0, processed_ = 0;
  bool homed_ = false;
  double home_sum_ = 0.0, home_t_end_ = 0.0, t_settled_ = 0.0;
  std::size_t home_n_ = 0;
  // Current bin sums and the previous bin ends.
  std::array<double, 7> acc_{};  // i_eq, sum_i2, power, temperature, force, theta, x_meas
  int acc_n_ = 0;
  bool acc_limited_ = false;
  std::size_t bins_ = 0;
  double prev_t_ = 0.0, prev_theta_ = 0.0, prev_w_ = 0.0;
  // Residual sums of squares and counts of the current check and of the last window_blocks.
  static constexpr int kMaxBlocks = 64;
  std::array<double, 3> blk_sq_{};
  std::array<int, 3> blk_n_{};
  std::array<std::array<double, 3>, kMaxBlocks> ring_sq_{};
  std::array<std::array<int, 3>, kMaxBlocks> ring_n_{};
  std::size_t blocks_ = 0;
  // Stalled bins (current-limited, |w| < stall_speed) of the current check and of the last
  // window_blocks, their excess sums, and the stalled-jam episode (ModeSeparator::ApplyJam).
  int blk_stall_n_ = 0;
  double blk_stall_sum_ = 0.0;
  std::array<int, kMaxBlocks> ring_stall_n_{};
  std::array<double, kMaxBlocks> ring_stall_sum_{};
  StallEpisode stall_;
  void ApplyStall(bool identified, WindowDiagnosis* d);
};

}  // namespace emaphm::diagnosis
