#pragma once
// Runs a scenario: builds the test bed, simulates it and summarises the run.

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "emaphm/core/time_series.h"
#include "emaphm/ema/scenario.h"
#include "emaphm/sim/simulator.h"

namespace emaphm::ema {

/// End-of-run figures (SI units). NaN where a quantity does not apply to the configuration.
struct RunSummary {
  double max_tracking_error = 0.0;  ///< max |cmd.position - test.ram.position| [m]
  double rms_tracking_error = 0.0;  ///< [m]
  double peak_phase_current = 0.0;  ///< max |test.motor.phase_k_current| [A]
  double rms_phase_current = 0.0;   ///< [A], over all three phases
  double peak_winding_temperature = 0.0;  ///< [K]
  double peak_surface_temperature = 0.0;  ///< [K]
  double time_at_current_limit = 0.0;     ///< [s] test drive
  double max_load_error = 0.0;            ///< max |cmd.load - load cell force| [N] (test bed)
  double peak_load_force = 0.0;           ///< [N]
  double electrical_energy = 0.0;         ///< [J] test motor
  double copper_energy = 0.0;             ///< [J]
  double final_ram_position = 0.0;        ///< [m]
  sim::SimulationSummary sim;
  double real_time_factor = 0.0;          ///< simulated / wall seconds
  /// "name value unit" lines.
  [[nodiscard]] std::string Report() const;
  /// Flat JSON object.
  [[nodiscard]] std::string ToJson() const;
};

struct RunResult {
  TimeSeries series;  ///< every output, with metadata
  RunSummary summary;
};

struct RunOptions {
  /// Keep every output in result.series. False: result.series holds the metadata only, and the
  /// rows reach `observer` as they are produced (memory independent of the duration).
  bool keep_series = true;
  /// Also sees every logged row (for example a streaming file writer). Not owned.
  sim::LogObserver* observer = nullptr;
};

/// Simulates the scenario. Never throws on numerical failure: a non-finite state or solver
/// failure is reported in summary.sim (termination and message) with the log truncated there.
/// The summary is accumulated row by row, so it is the same whether or not the series is kept.
[[nodiscard]] RunResult RunScenario(const Scenario& scenario,
                                    const std::function<void(double)>& progress = {},
                                    const RunOptions& options = {});

/// Metadata entries of a run of `scenario` (see AddScenarioMetadata).
[[nodiscard]] std::map<std::string, std::string> ScenarioMetadata(const Scenario& scenario);

/// Metadata entries written beside the data: version, seed, configuration, solver, resolved
/// parameters (JSON) and faults (JSON).
void AddScenarioMetadata(const Scenario& scenario, TimeSeries* ts);

/// Keeps only the channels matching the scenario's channel patterns (and time).
[[nodiscard]] TimeSeries SelectScenarioChannels(TimeSeries ts,
                                                const std::vector<std::string>& patterns);

}  // namespace emaphm::ema
