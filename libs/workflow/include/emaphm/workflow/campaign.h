#pragma once
// Diagnosis evaluation campaigns: many seeded (and dispersed) units of one simulated scenario,
// each diagnosed in memory and evaluated against the simulator's fault-truth channels, together
// with recorded runs that carry truth channels (`emaphm diagnose evaluate`). Many hours of
// operation are evaluated without writing a file per run.
//
// A campaign draws its units first (DrawUnits: seed and dispersed parameter values of each),
// then for each unit calls one swappable step, the UnitSimulator (by default one run of the
// scenario's test bed, built once), which returns the unit's
// logged series; diagnosis (diagnosis::Diagnose) and evaluation (diagnosis::EvaluateRun) follow,
// and the per-run totals are merged in run order (sums, so the result does not depend on how
// the runs are grouped). Deterministic: the same options give the same bytes.
//
// Dispersion of a parameter p with relative sigma s, for the unit with seed k:
//   p_k = p_nominal * (1 + s * N_k),  N_k the first normal of RandomStream(k, "dispersion." + p),
// p_nominal from the scenario with the overrides applied.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "emaphm/core/time_series.h"
#include "emaphm/diagnosis/diagnosis.h"
#include "emaphm/diagnosis/evaluation.h"
#include "emaphm/workflow/duty_cycle_envelope.h"

namespace emaphm::workflow {

/// Relative dispersion of one test-bed parameter (a dotted name of ema::BedParameterTable).
struct Dispersion {
  std::string key;
  double relative_sigma = 0.0;  ///< [1] in [0, 0.5)
};

/// Parses `--disperse` specs "KEY=RELATIVE_SIGMA"; throws InputError for a malformed spec, a
/// sigma outside [0, 0.5) or a key that is not a test-bed parameter.
[[nodiscard]] std::vector<Dispersion> ParseDispersions(const std::vector<std::string>& specs);

struct CampaignOptions {
  std::string scenario;                ///< scenario file
  int runs = 1;                        ///< number of units
  uint64_t first_seed = 1;             ///< seed of unit i = first_seed + i
  std::vector<std::string> overrides;  ///< "key=value" applied to every unit (before the seed)
  std::vector<Dispersion> dispersions;
  /// Duty cycles drawn per unit from this envelope (DrawDutyCycle with the unit's seed and the
  /// scenario's duration), applied after `overrides`; none: every unit runs the scenario's.
  std::optional<DutyCycleEnvelope> envelope;
  /// Units run on this many threads at once (1..1024); the totals are merged in unit order, so
  /// the result is the same bytes whatever the number.
  int threads = 1;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// The simulated part of `diagnose evaluate` from its command-line arguments (the CLI and the
/// Python module share it): `sets` are checked as --set arguments, `dispersions` parsed as
/// --disperse specs, the envelope loaded from `envelope_path` (empty: none) with the `draws`
/// (KEY=LO:HI) added to it. Throws InputError naming the bad argument (a --draw without an
/// envelope included).
[[nodiscard]] CampaignOptions EvaluationCampaignOptions(
    const std::string& scenario, int runs, uint64_t first_seed, int threads,
    const std::vector<std::string>& sets, const std::vector<std::string>& dispersions,
    const std::string& envelope_path, const std::vector<std::string>& draws);

/// One simulated unit of a campaign.
struct Unit {
  int index = 0;      ///< 0-based position in the campaign
  uint64_t seed = 0;  ///< the scenario's seed for this unit
  /// Dispersed parameter values (dotted name, SI value), in CampaignOptions::dispersions order.
  std::vector<std::pair<std::string, double>> parameters;
  /// The unit's drawn duty cycle (empty without an envelope).
  DrawnDutyCycle duty_cycle;
};

/// Draws every unit of the campaign (loads the scenario once for the nominal values). Throws
/// InputError for a bad scenario file or override.
[[nodiscard]] std::vector<Unit> DrawUnits(const CampaignOptions& options);

/// The per-unit step: simulates one unit and returns its logged series (with the fault-truth
/// channels). Throws std::runtime_error when the simulation fails.
using UnitSimulator = std::function<TimeSeries(const Unit& unit)>;

/// The default step: loads the scenario file with the overrides once and builds its test bed
/// once (ema::ScenarioRunner; with an envelope, once per unit with its duty cycle); each unit is a
/// run of that bed with RunSetup{seed, the scenario's faults, the unit's dispersed parameter
/// values}. Throws InputError for a bad scenario file or override (when called), std::runtime_error
/// when a unit's run fails. The step may be called from several threads at once.
[[nodiscard]] UnitSimulator ScenarioFileSimulator(const CampaignOptions& options);

/// What each run's diagnosis and evaluation use.
struct DiagnosisSetup {
  diagnosis::Calibration calibration;
  diagnosis::DiagnosisOptions options;
  diagnosis::EvaluationOptions evaluation;
};

/// A recorded run: its series (with truth channels) and the diagnosis samples extracted from it.
struct RecordedRun {
  TimeSeries series;
  diagnosis::SampleData samples;
};
/// Reads the recorded run named `name` (a file path; the caller owns the file formats).
using RecordedRunLoader = std::function<RecordedRun(const std::string& name)>;

/// Runs of one evaluation: simulated units and recorded runs (at least one of either).
struct EvaluationPlan {
  std::optional<CampaignOptions> campaign;
  std::vector<std::string> recorded;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

struct UnitResult {
  Unit unit;
  int detections = 0;  ///< detection events of the unit's run
  diagnosis::EvaluationTotals totals;
};

struct RecordedResult {
  std::string name;
  diagnosis::EvaluationTotals totals;
};

/// Result of an evaluation: the merged totals (units first, then recorded runs) and each run's.
struct EvaluationSummary {
  diagnosis::EvaluationTotals totals;
  std::vector<UnitResult> units;
  std::vector<RecordedResult> recorded;
};

/// `done` of `total` runs of `stage` ("simulated" or "recorded") are finished.
struct Progress {
  std::string_view stage;
  int done = 0;
  int total = 0;
};
using ProgressCallback = std::function<void(const Progress&)>;

/// Diagnoses and evaluates every unit of `options` on `options.threads` threads and merges them
/// in unit order; the first failing unit (lowest index) rethrows its exception. `progress` is
/// called from one thread at a time. `simulate` empty uses ScenarioFileSimulator(options).
[[nodiscard]] EvaluationSummary RunCampaign(const CampaignOptions& options,
                                            const DiagnosisSetup& setup,
                                            const ProgressCallback& progress = {},
                                            UnitSimulator simulate = {});

/// The whole evaluation: the campaign (if any), then the recorded runs through `load`.
[[nodiscard]] EvaluationSummary Evaluate(const EvaluationPlan& plan, const DiagnosisSetup& setup,
                                         const RecordedRunLoader& load,
                                         const ProgressCallback& progress = {},
                                         UnitSimulator simulate = {});

}  // namespace emaphm::workflow
