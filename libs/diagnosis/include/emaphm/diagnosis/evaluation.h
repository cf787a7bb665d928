#pragma once
// Evaluation of the diagnosis against runs with known truth (the simulator's fault-truth
// channels fault.<target>.<kind>):
//   winding truth   1 - min_k n_k, n_k from fault.test.motor.phase_k.turns_fraction.gain (n = gain)
//                   or .offset (n = 1 + offset)
//   friction truth  fault.test.bearing.friction.offset (fraction of torque capacity)
//   sensor truth    fault.test.sensor.ram_position.bias [m] (and .gain != 1 marks the mode active)
// Metrics (docs/diagnosis.md): severity RMSE per mode over windows where the truth is steady
// (split mild / moderate-to-severe at mild_fraction of full scale), detection delay per fault
// onset, false-alarm rate per hour of fault-free operation of that mode, missed detections, and
// the isolation confusion matrix over steady windows with no or a single fault. JSON report:
// diagnosis_json.h.

#include <array>
#include <string>
#include <vector>

#include "emaphm/core/time_series.h"
#include "emaphm/diagnosis/diagnosis.h"

namespace emaphm::diagnosis {

struct EvaluationOptions {
  /// Full scale of each severity (winding 1-n, friction fraction, bias [m]).
  std::array<double, 3> full_scale = {0.5, 0.2, 0.005};
  /// Truth level counted as a fault (onset of an episode, confusion-matrix class).
  std::array<double, 3> detect_level = {0.05, 0.01, 0.0005};
  double mild_fraction = 0.3;      ///< truth < mild_fraction * full scale is "mild"
  double steady_tolerance = 0.02;  ///< [1 of full scale] truth range within a steady window
  double detection_horizon = 5.0;  ///< [s] an onset not detected within this is missed
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// Accumulated metrics (sums, so runs can be merged).
struct EvaluationTotals {
  static constexpr int kClasses = 4;  ///< healthy, winding, bearing, sensor
  /// healthy, winding, bearing, sensor, unknown, demagnetization, multiple
  static constexpr int kPredicted = kNumModes + 2;
  std::array<double, 3> sq_err_mild{}, sq_err_severe{}, sq_err_nominal{};
  std::array<int, 3> n_mild{}, n_severe{}, n_nominal{};
  std::array<double, 3> max_err_mild{}, max_err_severe{};
  /// The same over the windows that resolve the severity (WindowDiagnosis::severity_resolved).
  std::array<double, 3> sq_err_mild_resolved{}, sq_err_severe_resolved{};
  std::array<int, 3> n_mild_resolved{}, n_severe_resolved{};
  /// The same windows, with the tracked severity (WindowDiagnosis::severity_tracked; equal to the
  /// window's where tracking is off).
  std::array<double, 3> sq_err_mild_tracked{}, sq_err_severe_tracked{};
  std::array<double, 3> max_err_mild_tracked{}, max_err_severe_tracked{};
  std::array<std::vector<double>, 3> delays;           ///< all detected onsets [s]
  std::array<std::vector<double>, 3> delays_moderate;  ///< onsets reaching mild_fraction FS
  std::array<int, 3> onsets{}, missed{};
  /// Per run whose last window has a steady fault of mode m at or above its detect level: the
  /// relative error |estimate - truth| / |truth| of the severity reported there (the tracked
  /// one where finite, else the window's); "final bias error" of issue 13's targets.
  std::array<std::vector<double>, 3> final_relative_error;
  std::array<int, kNumModes> false_alarms{};
  std::array<double, 3> fault_free_seconds{};
  double healthy_seconds = 0.0;  ///< time with no fault of any mode
  int false_alarms_any = 0;      ///< alarm rising edges in fully healthy time
  std::array<std::array<int, kPredicted>, kClasses> confusion{};
  /// Windows with a single steady winding short isolated as winding_short: shorted phase
  /// reported correctly, wrongly, or not identifiable (-1).
  int phase_correct = 0, phase_wrong = 0, phase_unidentified = 0;
  /// Runs in which mode m was isolated at some window, and at the last window; the first
  /// isolation time [s] of each such run.
  std::array<int, kNumModes> runs_with_mode{}, runs_final_mode{};
  std::array<std::vector<double>, kNumModes> first_isolated;
  int runs = 0;
  double seconds = 0.0;
  void Merge(const EvaluationTotals& o);
};

/// Evaluates one run's diagnosis against the truth channels in `truth` (the run's data).
[[nodiscard]] EvaluationTotals EvaluateRun(const DiagnosisResult& result, const TimeSeries& truth,
                                           const DiagnosisOptions& options,
                                           const EvaluationOptions& eval);

/// A fault-truth channel fault.<target>.<kind>[.<index>] that leaves its neutral value (1 for
/// gain, 0 for every other kind) by more than 1e-9 somewhere in the run.
struct ActiveFault {
  std::string channel;
  double first_time = 0.0;  ///< [s] first sample off neutral
  double value = 0.0;       ///< the channel's value there
};
/// The active fault-truth channels of a run (empty for recorded data, which has none).
[[nodiscard]] std::vector<ActiveFault> ActiveFaults(const TimeSeries& ts);

}  // namespace emaphm::diagnosis
