#pragma once
// Execution of a fault-insertion campaign (docs/campaigns.md): each planned run is simulated
// (the envelope point's test bed, built once with a fault slot for every inserted (target, kind),
// shared read-only by all threads; every run owns its context), diagnosed and scored against the
// injected truth; each completed run is written to the SQLite store in its own transaction, so
// an interrupted campaign (even kill -9) loses at most the runs in flight, and a resumed one
// runs only what is missing. A run that diverges, throws or exceeds the time limit is recorded
// with its status and message, and the campaign goes on. Results depend only on the spec: the
// same spec gives the same result tables whatever the thread count or interruptions.
//
// Scoring of one run, onset t0 (DXC terms, docs/campaigns.md):
//   detection        first alarm episode confirmed at t >= t0 (any output); time to detect
//                    = its confirmed time - t0
//   false alarm      an episode confirmed before t0 (fault runs) or at any time (healthy runs)
//   isolation        the conclusion: the specific outputs (not `unknown`) whose post-onset
//                    episodes are active at the end ("a+b" for an ambiguity group), else the
//                    last confirmed post-onset specific episode's output; correct if it contains
//                    the output isolating the inserted mode; time to isolate = first confirmed
//                    episode of the correct output - t0
//   severity error   the correct output's last severity estimate - mapped truth (SeverityMap)

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "emaphm/core/enum_names.h"
#include "emaphm/ema/run.h"
#include "emaphm/workflow/campaign_spec.h"

namespace emaphm::workflow {

enum class RunStatus { kOk, kDiverged, kError, kTimeout, kInvalid };
constexpr auto EnumNames(RunStatus) {
  return std::array{EnumEntry{RunStatus::kOk, "ok"}, EnumEntry{RunStatus::kDiverged, "diverged"},
                    EnumEntry{RunStatus::kError, "error"}, EnumEntry{RunStatus::kTimeout, "timeout"},
                    EnumEntry{RunStatus::kInvalid, "invalid"}};
}

/// One alarm episode of a run's diagnosis.
struct Detection {
  std::string output;  ///< diagnosis output name
  double first_exceed_s = 0.0, confirmed_s = 0.0, cleared_s = -1.0;  ///< [s]
  double confidence = 0.0;   ///< max confidence of the episode
  double severity = 0.0;     ///< last severity estimate (diagnosis units)
  double severity_sigma = 0.0;
};

/// The stored result of one run.
struct RunRecord {
  PlannedRun run;
  std::string envelope;  ///< envelope point name
  RunStatus status = RunStatus::kOk;
  std::string message;
  double wall_s = 0.0, simulate_s = 0.0, diagnose_s = 0.0;  ///< timings (not compared)
  double onset_s = std::numeric_limits<double>::quiet_NaN();  ///< NaN for healthy runs
  std::string expected_output;  ///< output isolating the inserted mode ("" = none linked)
  double truth_severity = std::numeric_limits<double>::quiet_NaN();  ///< diagnosis units
  double simulated_s = 0.0;     ///< simulated time reached
  bool detected = false;
  double detection_delay_s = std::numeric_limits<double>::quiet_NaN();
  /// "none" (no post-onset alarm), "unknown", a specific output or a group "a+b"
  std::string isolated_output;
  bool isolated_correct = false;
  double isolation_delay_s = std::numeric_limits<double>::quiet_NaN();
  double estimated_severity = std::numeric_limits<double>::quiet_NaN();
  double estimated_sigma = std::numeric_limits<double>::quiet_NaN();
  int false_alarms = 0;
  double fault_free_s = 0.0;  ///< time the false alarms are counted over [s]
  std::vector<Detection> detections;
};

/// Scores one run's diagnosis (see the header comment). `end_s` = simulated time reached.
void ScoreRun(const CampaignSpec& spec, const std::vector<Detection>& detections, double end_s,
              RunRecord* record);

/// The simulation step, swappable for tests: one run of `runner` for `setup`.
using RunSimulator = std::function<ema::RunResult(const PlannedRun& run, const ema::RunSetup& setup,
                                                  const ema::ScenarioRunner& runner,
                                                  const std::function<void(double)>& progress)>;

struct CampaignProgress {
  int64_t done = 0, total = 0, failed = 0;  ///< this session's runs
  double elapsed_s = 0.0;
};

struct CampaignRunOptions {
  int threads = 1;
  bool resume = false;  ///< complete an existing store (same spec hash) instead of a new one
  /// Run only the first max_runs runs of the plan still to do, then stop (as if killed); 0 = no
  /// limit. The same runs whatever the thread count.
  /// For tests of interruption and resume.
  int64_t max_runs = 0;
  std::function<void(const CampaignProgress&)> progress;  ///< after each stored run
  RunSimulator simulate;  ///< empty: ScenarioRunner::Run
  [[nodiscard]] bool IsValid(std::string* error) const;
};

struct CampaignRunSummary {
  int64_t planned = 0, already_done = 0, ran = 0;
  int64_t by_status[5] = {0, 0, 0, 0, 0};  ///< this session's runs, by RunStatus
  double wall_s = 0.0;
};

/// Runs (or resumes) the campaign into the store at `store_path`. A new campaign replaces any
/// file there; --resume refuses a store of another spec hash (InputError). Throws InputError
/// for bad options.
CampaignRunSummary RunFaultCampaign(const CampaignSpec& spec, const std::string& store_path,
                                    const CampaignRunOptions& options);

/// Simulates, diagnoses and scores one planned run (never throws for the run's own failures:
/// they are its status).
[[nodiscard]] RunRecord ExecuteRun(const CampaignSpec& spec, const PlannedRun& run,
                                   const ema::ScenarioRunner& runner, const RunSimulator& simulate);

/// The runner of an envelope point: its scenario with a fault slot for each inserted mode.
[[nodiscard]] ema::ScenarioRunner MakeEnvelopeRunner(const CampaignSpec& spec, int envelope);

}  // namespace emaphm::workflow
