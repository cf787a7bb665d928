#pragma once
// Tuning the rig twin to healthy recorded cycles (Ceres, numeric derivatives through the
// simulator) and checking it on other runs (docs/twin.md).
//
// Data: healthy cycles of the training runs, grouped by load level; per level the mean traces
// of position error e_k and drive current i_k over the cycles, and their pooled scatter
// sigma_e, sigma_i (standard deviation of a cycle about its level's mean). Cost
//   sum_levels sum_k ((e_sim,k - ebar_k) / sigma_e)^2 + ((i_sim,k - ibar_k) / sigma_i)^2,
// e_sim, i_sim the noise-free simulated traces at that load. Parameters: the position loop
// (K_p, K_i), friction by direction and load (F_c+, F_c-, mu), the drive's current law
// (P_q, eta_d) and supply-current limit, the axial stiffness (compliance), the step
// generator's acceleration ramp and the current sensor's lag, each bounded to a physical range.

#include <map>
#include <string>
#include <vector>

#include "emaphm/twin/rig_params.h"
#include "emaphm/validation/cycle.h"

namespace emaphm::twin {

/// Mean traces of the healthy cycles at one load level.
struct LoadLevelTraces {
  double load = 0.0;  ///< [N]
  int cycles = 0;
  std::vector<double> position_error;  ///< mean e_k [m]
  std::vector<double> current;         ///< mean i_k [A]
  double sigma_position_error = 0.0;   ///< [m] pooled scatter of a cycle about the mean
  double sigma_current = 0.0;          ///< [A]
};

/// Checks that every cycle was recorded on the rig's trapezoidal profile (its set point within
/// `tolerance` of SetPoint(profile, t) at every sample, and `samples` long), throwing InputError
/// at the first sample that is not ("file:line: 'set_point': ... not the trapezoidal profile").
void CheckCyclesFitRig(const RigParams& params, const std::vector<validation::RigCycle>& cycles,
                       double tolerance = 1.0e-4);

/// Mean traces per load level (loads within 0.5 % are one level) of the cycles whose run is in
/// `runs` (all runs if empty) and condition is "normal".
[[nodiscard]] std::vector<LoadLevelTraces> HealthyTraces(
    const std::vector<validation::RigCycle>& cycles, const std::vector<int>& runs);

/// Dotted names of the parameters TuneRig can identify, in order.
[[nodiscard]] std::vector<std::string> TunableParameters();

struct TuningOptions {
  std::vector<int> runs{1, 2, 3, 4};  ///< training runs (healthy cycles only)
  std::vector<std::string> parameters;  ///< subset of TunableParameters() (empty: all)
  int max_iterations = 25;
  double step = 2.0e-4;               ///< integration step while tuning [s]
  [[nodiscard]] bool IsValid(std::string* error) const;
};

struct TunedParameter {
  std::string name;  ///< dotted key of the rig configuration ("friction.coulomb_extend")
  double initial = 0.0;
  double value = 0.0;
  double lower = 0.0, upper = 0.0;
};

struct TuningSummary {
  RigParams params;  ///< the tuned table (integration step restored)
  std::vector<TunedParameter> parameters;
  double initial_cost = 0.0, final_cost = 0.0;  ///< 1/2 sum of squared scaled residuals
  int residuals = 0;
  int iterations = 0;
  bool usable = false;
  std::string report;  ///< Ceres' brief report
};

/// Tunes `start` to the healthy cycles of `options.runs`. Throws InputError when the data do not
/// fit the rig (CheckCyclesFitRig) or hold no healthy cycle of those runs.
[[nodiscard]] TuningSummary TuneRig(const RigParams& start,
                                    const std::vector<validation::RigCycle>& cycles,
                                    const TuningOptions& options = {});

/// RMS errors of one signal in one movement at one load level.
struct TraceErrors {
  double twin = 0.0;     ///< RMS(real cycle - simulated noise-free trace) over the test cycles
  double scatter = 0.0;  ///< RMS(real cycle - mean of the training cycles), the same cycles
  [[nodiscard]] double ratio() const { return twin / scatter; }
};
struct MovementCheck {
  double load = 0.0;     ///< [N]
  std::string movement;  ///< "extension", "dwell" or "retraction"
  int cycles = 0;
  TraceErrors position_error;  ///< [m]
  TraceErrors current;         ///< [A]
};

/// Compares the twin with the healthy cycles of `test_runs`, per load and movement, against the
/// run-to-run scatter (test cycles about the mean of the `train_runs` cycles).
[[nodiscard]] std::vector<MovementCheck> CheckTwin(const RigParams& params,
                                                   const std::vector<validation::RigCycle>& cycles,
                                                   const std::vector<int>& train_runs,
                                                   const std::vector<int>& test_runs);

}  // namespace emaphm::twin
