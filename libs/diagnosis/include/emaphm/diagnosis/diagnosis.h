#pragma once
// The model-based diagnosis pipeline: calibration of the reduced model on healthy data, then
// sliding-window estimation, recursive estimation, detection, isolation and severity on a run.
// Works on emaphm::TimeSeries (file reading and channel maps are done by the caller); JSON
// conversion of the results is in diagnosis_json.h.

#include <string>
#include <vector>

#include "emaphm/core/enum_names.h"
#include "emaphm/core/time_series.h"
#include "emaphm/diagnosis/detection.h"
#include "emaphm/diagnosis/mode_separation.h"
#include "emaphm/diagnosis/phase_asymmetry.h"
#include "emaphm/diagnosis/recursive_estimator.h"
#include "emaphm/diagnosis/reduced_model.h"
#include "emaphm/diagnosis/severity_tracker.h"
#include "emaphm/diagnosis/window_estimator.h"

namespace emaphm::diagnosis {

struct WindowOptions {
  double length = 1.0;         ///< [s] window length
  double step = 0.25;          ///< [s] hop between window starts (overlap = length - step)
  double bin = 0.01;           ///< [s] averaging bin of the reduced model
  double limit_guard = 0.005;  ///< [s] samples this close to a current-limited one are excluded
  /// [s] bins this close to a current-limited sample are fitted but left out of the residual
  /// RMS (the `unknown` indicator); no effect at or below limit_guard (docs/diagnosis.md §3).
  double residual_limit_guard = 0.0;
  /// Commutation-ripple harmonics 6k, k = 1..this, whose aliases exclude a bin from the torque
  /// and power equations (MarkRippleAliasedBins; 0 = off).
  int ripple_harmonics = 0;
  /// Longest extended window, in window lengths (1 = off; 2 or 4). Where no window of `length`
  /// has identified the motor parameters for the last (k - 1) lengths (a slow move with long
  /// dwells: no 1 s window holds both directions of motion), a window of k lengths ending at
  /// the same time, k = 2, 4, ... up to this, is estimated instead, on every k-th step only, so
  /// the extended windows overlap as much as the regular ones (docs/diagnosis.md §3).
  int extend = 1;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// Solver settings of Calibrate.
struct CalibrationOptions {
  int max_iterations = 100;  ///< per pass of the torque and power fit
  double loss_scale = 3.0;   ///< [1] Huber scale, in units of the residual scale
  [[nodiscard]] bool IsValid(std::string* error) const;
};

struct DiagnosisOptions {
  SignalNames signals;
  ExtractOptions extract;
  WindowOptions window;
  WindowEstimatorOptions estimator;
  EfficiencyTrackerOptions efficiency_tracking;
  RecursiveEstimatorOptions recursive;
  bool run_recursive = true;
  DetectionOptions detection;
  /// Phase-asymmetry isolation of winding alarms (config section `isolation`; off by default and
  /// on board).
  PhaseAsymmetryOptions isolation;
  /// Backlash and jam told from the position sensor, bearing wear and winding short (config
  /// section `separation`; off by default and on board; mode_separation.h).
  SeparationOptions separation;
  /// The severity tracked over the windows (config section `severity_tracking`; off by default
  /// and on board; severity_tracker.h).
  SeverityTrackingOptions severity_tracking;
  CalibrationOptions calibration;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// Fit quality of the calibrated model on the healthy data.
struct FitQuality {
  int bins = 0;
  double r2_torque = 0.0, r2_power = 0.0, r2_position = 0.0;     ///< coefficient of determination
  double rms_torque = 0.0, rms_power = 0.0, rms_position = 0.0;  ///< [N m], [W], [m]
};

/// Everything `diagnose run` needs from `diagnose calibrate`.
struct Calibration {
  ReducedModelParams model;
  ResidualScales scales;
  FitQuality fit;
  std::array<HealthyStats, kNumIndicators> healthy{};
  Thresholds thresholds;
  /// Healthy statistics and threshold of the phase asymmetry (h = 0: not calibrated, unused).
  AsymmetryThreshold asymmetry;
  int healthy_windows = 0;
  double healthy_seconds = 0.0;
};

/// How the nonlinear fit of Calibrate ended (Ceres' termination types, collapsed).
enum class CalibrationStatus {
  kConverged,      ///< both passes met a convergence tolerance
  kNoConvergence,  ///< a pass stopped at max_iterations (the result is not trustworthy)
  kFailure,        ///< a pass failed (numerical failure, unusable solution)
};
constexpr auto EnumNames(CalibrationStatus) {
  return std::array{EnumEntry{CalibrationStatus::kConverged, "converged"},
                    EnumEntry{CalibrationStatus::kNoConvergence, "no_convergence"},
                    EnumEntry{CalibrationStatus::kFailure, "failure"}};
}

/// Outcome of Calibrate (Ceres-style summary of its two fit passes).
struct CalibrationSummary {
  CalibrationStatus status = CalibrationStatus::kFailure;
  std::string message;  ///< the solver's message of the worst pass ("" when converged)
  int iterations = 0;   ///< total over both passes
  double initial_cost = 0.0, final_cost = 0.0;  ///< of the last pass (Ceres' 1/2 sum rho)
  [[nodiscard]] bool converged() const { return status == CalibrationStatus::kConverged; }
  /// One line: "converged after N iterations (cost a -> b)" or the status and message.
  [[nodiscard]] std::string BriefReport() const;
};

/// Fits the nominal parameters (k_t, R_ref, P_0, tau_c, b, J, eta_d, eta_b, s, x_0) to healthy
/// runs by robust least squares of the three equations (kappa = 1, g = 1, bias = 0), sets the
/// residual scales to the healthy residual RMS, then runs the window estimator over the same
/// runs to collect the indicator statistics and set the thresholds. `initial` supplies the
/// geometry, ratings and starting values. Throws InputError for too few usable bins; a fit that
/// does not converge is reported in the summary (and `*calibration` then holds its last iterate).
[[nodiscard]] CalibrationSummary Calibrate(const std::vector<SampleData>& healthy_runs,
                                           const ReducedModelParams& initial,
                                           const DiagnosisOptions& options,
                                           Calibration* calibration);

/// One window's results.
struct WindowRecord {
  WindowEstimate estimate;
  WindowDiagnosis diagnosis;
  PhaseAsymmetry asymmetry;  ///< invalid (NaN statistic) when the isolation is off
  FlankPlay play;            ///< the play indicator (NaN when off or not observable)
  std::array<double, kRlsNumParams> recursive{};  ///< RLS state at the window end
  std::array<double, kRlsNumParams> recursive_sigma{};
};

/// An alarm episode of one mode.
struct DetectionEvent {
  int mode = 0;
  double first_exceed_time = 0.0;  ///< [s] end of the first exceeding window of the episode
  double confirmed_time = 0.0;     ///< [s] end of the window that confirmed it
  double cleared_time = -1.0;      ///< [s] -1 while still active at the end of the run
  double max_severity = 0.0;
  double last_severity = 0.0, last_severity_sigma = 0.0;
  double max_confidence = 0.0;
  int shorted_phase = -1;  ///< winding_short: the last identified phase (-1: not identifiable)
};

struct DiagnosisResult {
  std::vector<WindowRecord> windows;
  std::vector<DetectionEvent> events;
  std::size_t samples = 0, nan_skipped = 0;
  double duration = 0.0;     ///< [s]
  double sample_rate = 0.0;  ///< [Hz] median
};

/// Runs the pipeline on one run.
[[nodiscard]] DiagnosisResult Diagnose(const SampleData& data, const Calibration& calibration,
                                       const DiagnosisOptions& options);

/// Only the window estimates (no detection) - used by calibration and benchmarks.
[[nodiscard]] std::vector<WindowEstimate> EstimateWindows(const SampleData& data,
                                                          const ReducedModelParams& model,
                                                          const ResidualScales& scales,
                                                          const DiagnosisOptions& options);

/// The phase asymmetry of each window of EstimateWindows (same windows; empty when the run has
/// no phase currents).
[[nodiscard]] std::vector<PhaseAsymmetry> EstimateWindowAsymmetries(
    const SampleData& data, const DiagnosisOptions& options);

/// The flank play of each window of EstimateWindows (same windows), with `model` referenced on
/// the run (mode_separation.h).
[[nodiscard]] std::vector<FlankPlay> EstimateWindowPlays(const SampleData& data,
                                                         const ReducedModelParams& model,
                                                         const DiagnosisOptions& options);

/// Per-window output as a time series (time = window end), channel names "diag.*" / "rls.*".
[[nodiscard]] TimeSeries ResultToTimeSeries(const DiagnosisResult& result);

}  // namespace emaphm::diagnosis
