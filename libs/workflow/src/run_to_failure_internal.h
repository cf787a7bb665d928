#pragma once
// Pieces of the run-to-failure simulation shared by its sources and tests (not installed).

#include <memory>
#include <vector>

#include "emaphm/diagnosis/config.h"
#include "emaphm/ema/run.h"
#include "emaphm/prognostics/lost_motion.h"
#include "emaphm/workflow/run_to_failure.h"

namespace emaphm::workflow {

/// One reduced-fidelity mission run, binned for the thermal network.
struct MissionRun {
  double duration = 0.0;                    ///< [s] d
  double step = 0.0;                        ///< [s] bin width (d / bins)
  std::vector<double> heat;                 ///< [W] copper loss per bin
  std::vector<double> winding_temperature;  ///< [K] the run's own T_w at each bin's middle
  double ram_power = 0.0;                   ///< [W] time mean of |F v|
};

/// The two thermal nodes carried between segments.
struct ThermalState {
  double winding = 0.0;  ///< [K]
  double surface = 0.0;  ///< [K]
  double peak_winding = 0.0;
};

/// A mission's thermal network and copper resistance law.
struct ThermalSetting {
  ema::ThermalParams params;
  double ambient = 293.15;                ///< [K]
  double temperature_coefficient = 0.0;   ///< [1/K]
  double reference_temperature = 293.15;  ///< [K]
};

/// Bins a mission run from `settle` [s] after its start to its end: heat from the copper-energy
/// channel, P = <|F v|> (trapezoid).
[[nodiscard]] MissionRun SummariseMission(const TimeSeries& ts, double thermal_step, double settle,
                                          const std::string& scenario);

/// Integrates the thermal network over `service_time` of back-to-back repetitions of `m`
/// from `state` (RK4 at the bin width) and returns the segment's mean stress {<AF>, <P>}.
[[nodiscard]] degradation::Stress CarryThermal(const MissionRun& m, const ThermalSetting& th,
                                               double service_time,
                                               const degradation::ProgressionModel& model,
                                               ThermalState* state);

/// What thermal memory adds to the variance rate of the cumulative stress over the
/// independent-missions value (RunToFailureBench::memory_variance_rate): segment k (mission
/// drawn[k], stress stress[k]) is its mission's mean plus a deviation, s_k = mu_j + e_k;
///   tau [gamma_0^ee + 2 sum_{l=1..10} (gamma_l^de + gamma_l^ed + gamma_l^ee)],
/// d_k = mu_{j_k} - sum_j fraction_j mu_j, gamma_l^ab = (1/N) sum_k a_k b_{k+l}. The mission
/// means' own lag covariances are left out: the draws are independent.
[[nodiscard]] double ThermalMemoryVarianceRate(const std::vector<RtfMission>& missions,
                                               const std::vector<std::size_t>& drawn,
                                               const std::vector<double>& stress,
                                               const std::vector<double>& mission_mean,
                                               double tau);

/// What a health check gives.
struct HealthCheck {
  double severity = 0.0;  ///< mean of the windows' severity estimates (NaN: none)
  double sigma = 0.0;     ///< its one-sigma uncertainty
  double current_limit_fraction = 0.0;
  double max_tracking_error = 0.0;  ///< [m]
};

struct RunToFailureBench::Impl {
  explicit Impl(const RtfScenario& scenario);
  ~Impl();
  [[nodiscard]] MissionRun RunMission(std::size_t mission, const ema::ParameterSetting& target,
                                      uint64_t seed, double thermal_step, double settle) const;
  /// The screw's lost-motion measurement on a check's series (prognostics/lost_motion.h).
  [[nodiscard]] prognostics::LostMotionEstimate LostMotion(const TimeSeries& ts) const;
  [[nodiscard]] HealthCheck RunCheck(const ema::ParameterSetting& target, uint64_t seed,
                                     degradation::Mechanism mechanism) const;

  std::vector<std::unique_ptr<ema::ScenarioRunner>> missions;
  std::vector<ThermalSetting> thermal;  ///< per mission
  std::unique_ptr<ema::ScenarioRunner> check;
  diagnosis::DiagnosisConfig diagnosis;
  diagnosis::Calibration calibration;
};

}  // namespace emaphm::workflow
