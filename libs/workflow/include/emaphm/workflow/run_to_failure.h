#pragma once
// Run-to-failure trajectories driven by the simulated physics, and the prognoser's evaluation on
// them (`emaphm prognose evaluate CONFIG --scenario RTF.yaml`; docs/prognostics.md §10).
//
// Time-scale separation. Degradation is slow against the actuator dynamics, so a trajectory is a
// sequence of service segments of length T_seg. In segment k a mission j is drawn from the
// operating profile (fractions as probabilities) and simulated once in reduced fidelity
// (ema::ScenarioRunner, its RunSetup carrying the current fault-target value
// degradation::FaultTargetValue). From that run, after its settle time (start from rest):
//   heat q(tau) = d E_copper / d tau, ram power P(tau) = |F_load_cell(tau) v_ram(tau)|;
// the segment stands for T_seg / d_j back-to-back repetitions of the mission. The winding
// temperature over the segment is the bed's own two-node network (ema::ThermalDerivatives)
// integrated from the state the previous segment ended in, driven by the repeated heat corrected
// for the copper resistance at the carried temperature,
//   q'(t) = q(t mod d) (1 + a (T_w(t) - T_ref)) / (1 + a (T_w,sim(t mod d) - T_ref)),
// so the thermal state carries over between segments (the reduced run itself starts at ambient).
// The segment's stress is the time mean over T_seg, AF = <AF(T_w)>, P = <P>, and the damage is
// advanced by degradation::Advance over T_seg: exact for any stress history with that mean,
// since a law's state depends on the use only through the cumulative stress. The approximation
// is that the fault target is held over the segment (the stress of a growing fault lags by one
// segment). Every `check_interval` a full-fidelity health check runs the check scenario with the
// current fault-target value; diagnosis::Diagnose (bundled calibration) gives the severity
// measurement (mean of the windows' estimates, sigma below) and the check's RunSummary the
// functional criteria. Screw wear has no diagnosis estimate: its measurement is the lost-motion
// indicator (prognostics/lost_motion.h) on the check's motor angle, ram position and load cell,
// which needs a check under a reversing load.
//
// End of life: the first of (a) the severity reaching the threshold, at the exact crossing
// inside the segment (degradation::TimeToSeverity at the segment's stress), (b) a functional
// failure seen on a health check (share of the check at the drive current limit above a
// fraction, or max |position error| above a tolerance), at that check's time.
//
// Seeds: run r of a spec with seed S has seed RandomStream(S, "rtf.run.<r>").NextU64(); its
// unit multipliers, mission draws, and the seeds of its segment and check runs come from named
// streams of that seed, so results do not depend on the thread count.

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "emaphm/core/enum_names.h"
#include "emaphm/diagnosis/config.h"
#include "emaphm/ema/run.h"
#include "emaphm/prognostics/config.h"

namespace emaphm::workflow {

/// One mission type of the operating profile: the duty scenario with `overrides` applied.
struct RtfMission {
  std::string name;
  double fraction = 1.0;               ///< [1] probability of the mission per segment
  std::vector<std::string> overrides;  ///< "key=value" as `simulate --set`
};

/// The FMECA-like end-of-life definition. NaN switches a criterion off.
struct RtfEndOfLife {
  double severity = std::numeric_limits<double>::quiet_NaN();  ///< NaN = the config's threshold
  /// [1] functional failure: share of a health check spent at the drive current limit.
  double current_limit_fraction = std::numeric_limits<double>::quiet_NaN();
  /// [m] functional failure: max |cmd.position - ram position| on a health check.
  double tracking_tolerance = std::numeric_limits<double>::quiet_NaN();
  /// [s] required warning lead time (the warning figures of the report; NaN = not reported).
  double required_lead = std::numeric_limits<double>::quiet_NaN();
};

/// A run-to-failure scenario file (examples/prognostics/rtf-*.yaml). Paths are resolved.
struct RtfScenario {
  std::string source;
  std::string duty_scenario;         ///< reduced-fidelity scenario of one mission
  std::vector<RtfMission> missions;  ///< fractions sum to 1
  double segment_time = 900.0;       ///< [s] T_seg, service time one simulated mission stands for
  /// [s] start of each mission run left out of its stress (start-up from rest, load ramp): the
  /// part after it is the repeated cycle.
  double settle_time = 0.0;
  std::string check_scenario;      ///< full-fidelity health-check scenario
  std::string diagnosis_config;    ///< diagnosis config with its calibration
  double check_interval = 3600.0;  ///< [s] a multiple of segment_time
  /// Adaptive checking (`health_check.after_detection`): once a check measures a severity >=
  /// detection_severity, the checks come every detected_check_interval (a divisor of
  /// segment_time; each segment's mission is then carried in that many parts). NaN = off.
  double detection_severity = std::numeric_limits<double>::quiet_NaN();
  double detected_check_interval = std::numeric_limits<double>::quiet_NaN();  ///< [s]
  RtfEndOfLife end_of_life;
  double max_service_time = 1.0e6;  ///< [s] a unit not failed by then has no end of life
  double thermal_step = 0.5;        ///< [s] bin and step of the carried thermal network
  /// The prognoser is told the stress of each check interval (usage monitoring).
  bool measured_usage = true;
  /// The prognoser's future use: the missions' stress on the healthy unit (`missions`) or the
  /// config's `usage` (`config`).
  bool expected_usage_from_missions = true;
  uint64_t seed = 1;
  /// The design model's prognostic algorithm this trajectory set evaluates (`design_algorithm`;
  /// empty = none): written beside the warning figures so that `design analyze --measured`
  /// replaces its declared detection probability and lead time.
  std::string design_algorithm;
};

/// Loads and checks a run-to-failure scenario; InputError with file:line:column and key.
[[nodiscard]] RtfScenario LoadRunToFailureScenario(const std::string& path);

enum class EndOfLifeCause { kNone, kSeverity, kCurrentLimit, kTracking };
constexpr auto EnumNames(EndOfLifeCause) {
  return std::array{EnumEntry{EndOfLifeCause::kNone, "none"},
                    EnumEntry{EndOfLifeCause::kSeverity, "severity"},
                    EnumEntry{EndOfLifeCause::kCurrentLimit, "current_limit"},
                    EnumEntry{EndOfLifeCause::kTracking, "tracking"}};
}

/// Everything built once per evaluation (immutable; shared by the worker threads): one test
/// bed per mission, the health-check bed, the diagnosis setup, the progression.
class RunToFailureBench {
 public:
  /// Loads the scenarios and the diagnosis config and calibration; throws InputError.
  RunToFailureBench(const RtfScenario& scenario, const prognostics::PrognosticsConfig& config);
  ~RunToFailureBench();

  [[nodiscard]] const RtfScenario& scenario() const { return scenario_; }
  [[nodiscard]] const degradation::ProgressionModel& progression() const { return progression_; }
  [[nodiscard]] double end_of_life_severity() const { return threshold_; }
  /// The prognoser's future use, characterised on the healthy unit: each mission simulated once,
  /// then 1000 segments drawn from the profile with the thermal state carried over (after a
  /// warm-up of six surface time constants); mission j's stress is its mean over the segments
  /// that drew it, as a usage segment with AF(T) = <AF> and F = <P> at v = 1 m/s
  /// (mission_duration = segment_time).
  [[nodiscard]] const degradation::Usage& mission_usage() const { return mission_usage_; }
  /// [stress^2 s] what the thermal memory adds to the variance rate of the cumulative stress
  /// over the independent-missions value tau sigma^2 of mission_usage(): segment k's stress is
  /// its mission's mean plus a deviation e_k set by the thermal state it starts from, and a hot
  /// mission warms the segments after it. From the same characterisation sequence,
  ///   tau [gamma_0^ee + 2 sum_{l=1..10} (gamma_l^de + gamma_l^ed + gamma_l^ee)],
  /// d_k the mission mean's deviation from the mean, gamma_l^ab the lag-l cross-covariance.
  /// Insulation only (0 for wear: |F v| has no memory). The prognoser's variance rate is the
  /// sum (`expected_usage: missions`).
  [[nodiscard]] double memory_variance_rate() const { return memory_variance_rate_; }

  struct Impl;
  [[nodiscard]] const Impl& impl() const { return *impl_; }

 private:
  RtfScenario scenario_;
  degradation::ProgressionModel progression_;
  double threshold_ = 0.0;
  degradation::Usage mission_usage_;
  double memory_variance_rate_ = 0.0;
  std::unique_ptr<Impl> impl_;
};

/// One simulated unit to its end of life.
struct RtfTrajectory {
  prognostics::MeasurementSeries series;  ///< health-check measurements before the end of life
  std::vector<double> true_severity;      ///< at each measurement
  double end_of_life = std::numeric_limits<double>::infinity();  ///< [s]
  EndOfLifeCause cause = EndOfLifeCause::kNone;
  double multipliers[degradation::kMaxRateParameters] = {1.0, 1.0};
  int segments = 0;                       ///< reduced-fidelity mission runs
  int checks = 0;                         ///< health checks
  double peak_winding_temperature = 0.0;  ///< [K] of the carried thermal state
};

/// Simulates unit `seed` (the run seed, see the header comment). Throws std::runtime_error
/// when a simulation fails.
[[nodiscard]] RtfTrajectory SimulateRunToFailure(const RunToFailureBench& bench, uint64_t seed);

/// Exact-law part of one segment, exposed for the tests: advances `state` over `duration` at
/// `stress` with `scales`; returns the crossing time of `threshold` inside it (+inf if none).
[[nodiscard]] double AdvanceSegment(const degradation::ProgressionModel& model,
                                    const degradation::Stress& stress, double duration,
                                    const double* scales, double threshold,
                                    degradation::ProgressionState* state);

struct RtfRunResult {
  uint64_t seed = 0;
  EndOfLifeCause cause = EndOfLifeCause::kNone;
  double warning_lead = std::numeric_limits<double>::quiet_NaN();  ///< [s] (required_lead set)
};

struct RtfEvaluation {
  prognostics::EvaluationSummary summary;
  std::vector<RtfRunResult> runs;                                         ///< per run, in run order
  double warning_lead_median = std::numeric_limits<double>::quiet_NaN();  ///< [s]
  double warning_lead_p10 = std::numeric_limits<double>::quiet_NaN();     ///< [s]
  double timely_warning_probability = std::numeric_limits<double>::quiet_NaN();
};

/// Simulates `runs` units (spec seed `seed`), tracks each with the config's prognoser on its
/// health-check measurements, scores them (prognostics::EvaluateTrajectory) and aggregates as
/// the synthetic evaluation does. Same result whatever `threads`. `between_runs` is called
/// before each trajectory (prognostics::ForEachRun): a cancellation hook.
[[nodiscard]] RtfEvaluation EvaluateRunToFailure(const prognostics::PrognosticsConfig& config,
                                                 const RtfScenario& scenario, int runs,
                                                 uint64_t seed, int threads,
                                                 const std::function<void()>& between_runs = {});

/// The evaluate JSON (prognostics::EvaluationToJson) with the run-to-failure fields: source,
/// scenario, end-of-life causes per run, warning figures.
[[nodiscard]] nlohmann::json RunToFailureToJson(const RtfEvaluation& e,
                                                const prognostics::PrognosticsConfig& config,
                                                const RtfScenario& scenario);

}  // namespace emaphm::workflow
