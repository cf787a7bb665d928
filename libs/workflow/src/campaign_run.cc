#include "emaphm/workflow/campaign_run.h"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <set>
#include <stdexcept>

#include "emaphm/core/error.h"
#include "emaphm/diagnosis/detection.h"
#include "emaphm/ema/scenario.h"
#include "emaphm/workflow/campaign_dispatch.h"
#include "elapsed.h"

namespace emaphm::workflow {

namespace dx = emaphm::diagnosis;

namespace {

using Clock = std::chrono::steady_clock;

struct TimeLimitReached {};

std::vector<Detection> DetectionsOf(const dx::DiagnosisResult& res) {
  std::vector<Detection> out;
  for (const dx::DetectionEvent& e : res.events) {
    out.push_back({std::string(EnumName(static_cast<dx::Mode>(e.mode))), e.first_exceed_time,
                   e.confirmed_time, e.cleared_time, e.max_confidence, e.last_severity,
                   e.last_severity_sigma});
  }
  return out;
}

}  // namespace

bool CampaignRunOptions::IsValid(std::string* error) const {
  if (threads < 1 || threads > 1024) {
    if (error != nullptr) *error = "--threads must be in [1, 1024]";
    return false;
  }
  if (max_runs < 0) {
    if (error != nullptr) *error = "max_runs must be >= 0";
    return false;
  }
  return true;
}

void ScoreRun(const CampaignSpec& spec, const std::vector<Detection>& detections, double end_s,
              RunRecord* r) {
  const bool healthy = r->run.failure_mode.empty();
  const double t0 = healthy ? std::numeric_limits<double>::infinity() : spec.onset.time;
  r->onset_s = healthy ? std::nan("") : t0;
  r->fault_free_s = std::min(t0, end_s);
  r->isolated_output = "none";
  if (!healthy) {
    if (const DiagnosisOutputLink* l = FindOutputFor(spec.outputs, r->run.failure_mode)) {
      r->expected_output = l->output;
      r->truth_severity = l->severity(r->run.severity);
    }
  }
  // Isolation: the diagnosis's conclusion. The specific outputs (not unknown) whose post-onset
  // episodes are still active at the end of the run; several form an ambiguity group ("a+b",
  // names in order). With none active at the end, the last confirmed specific episode's output.
  std::set<std::string> active_at_end;
  const Detection* last_specific = nullptr;
  const Detection* correct_first = nullptr;
  const Detection* correct_last = nullptr;
  for (const Detection& d : detections) {
    if (d.confirmed_s < t0) {
      ++r->false_alarms;
      continue;
    }
    if (!r->detected) {
      r->detected = true;
      r->detection_delay_s = d.confirmed_s - t0;
    }
    if (d.output != "unknown") {
      if (d.cleared_s < 0.0) active_at_end.insert(d.output);
      if (last_specific == nullptr || d.confirmed_s >= last_specific->confirmed_s) {
        last_specific = &d;
      }
    }
    if (!r->expected_output.empty() && d.output == r->expected_output) {
      if (correct_first == nullptr) correct_first = &d;
      correct_last = &d;
    }
  }
  if (healthy) return;
  if (!active_at_end.empty()) {
    r->isolated_output.clear();
    for (const std::string& o : active_at_end) {
      r->isolated_output += (r->isolated_output.empty() ? "" : "+") + o;
    }
  } else if (last_specific != nullptr) {
    r->isolated_output = last_specific->output;
  } else if (r->detected) {
    r->isolated_output = "unknown";
  }
  r->isolated_correct = !r->expected_output.empty() &&
                        (r->isolated_output == r->expected_output ||
                         active_at_end.count(r->expected_output) > 0);
  if (correct_first != nullptr) r->isolation_delay_s = correct_first->confirmed_s - t0;
  if (correct_last != nullptr) {
    r->estimated_severity = correct_last->severity;
    r->estimated_sigma = correct_last->severity_sigma;
  }
}

ema::ScenarioRunner MakeEnvelopeRunner(const CampaignSpec& spec, int envelope) {
  const EnvelopePoint& p = spec.envelope[static_cast<std::size_t>(envelope)];
  ema::Scenario s = ema::LoadScenarioFile(p.scenario, p.overrides);
  s.run.faults.clear();
  s.bed.faults.clear();
  for (const InsertedMode& m : spec.modes) {
    sim::FaultSlot slot{m.link.target, m.kind, ""};
    if (std::find(s.bed.faults.begin(), s.bed.faults.end(), slot) == s.bed.faults.end()) {
      s.bed.faults.push_back(slot);
    }
  }
  return ema::ScenarioRunner(std::move(s));
}

RunRecord ExecuteRun(const CampaignSpec& spec, const PlannedRun& run,
                     const ema::ScenarioRunner& runner, const RunSimulator& simulate) {
  const auto start = Clock::now();
  RunRecord r;
  r.run = run;
  r.envelope = spec.envelope[static_cast<std::size_t>(run.envelope)].name;
  ema::RunSetup setup;
  setup.seed = run.seed;
  setup.faults = FaultsOf(spec, run);
  for (const auto& [key, value] : run.parameters) setup.parameters.push_back({key, value});
  const auto finish = [&](RunStatus status, std::string message) {
    r.status = status;
    r.message = std::move(message);
    r.wall_s = Seconds(start);
    return r;
  };
  std::string why;
  if (!runner.ValidateRunSetup(setup, &why)) return finish(RunStatus::kInvalid, why);
  const auto deadline = start + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(spec.time_limit));
  const auto watch = [deadline](double) {
    if (Clock::now() > deadline) throw TimeLimitReached{};
  };
  try {
    ema::RunResult res = simulate ? simulate(run, setup, runner, watch) : runner.Run(setup, watch);
    r.simulate_s = Seconds(start);
    r.simulated_s = res.summary.sim.end_time;
    if (!res.summary.sim.ok()) {
      return finish(RunStatus::kDiverged,
                    fmt::format("{}: {}", EnumName(res.summary.sim.termination),
                                res.summary.sim.message));
    }
    const auto t_diag = Clock::now();
    dx::ExtractOptions eo = spec.diagnosis.options.extract;
    eo.source_name = run.name;
    const dx::SampleData samples = dx::ExtractSamples(res.series, spec.diagnosis.options.signals, eo);
    const dx::DiagnosisResult diag =
        dx::Diagnose(samples, spec.diagnosis.calibration, spec.diagnosis.options);
    r.diagnose_s = Seconds(t_diag);
    r.detections = DetectionsOf(diag);
    ScoreRun(spec, r.detections, r.simulated_s, &r);
    if (Clock::now() > deadline) {
      return finish(RunStatus::kTimeout,
                    fmt::format("diagnosis exceeded the time limit of {} s", spec.time_limit));
    }
  } catch (const TimeLimitReached&) {
    return finish(RunStatus::kTimeout,
                  fmt::format("simulation exceeded the time limit of {} s", spec.time_limit));
  } catch (const std::exception& e) {
    return finish(RunStatus::kError, e.what());
  }
  return finish(RunStatus::kOk, "");
}

CampaignRunSummary RunFaultCampaign(const CampaignSpec& spec, const std::string& store_path,
                                    const CampaignRunOptions& options) {
  CampaignDispatcher dispatcher(spec, store_path, options);
  LocalExchange exchange(dispatcher);
  const int threads = static_cast<int>(
      std::max<int64_t>(1, std::min<int64_t>(options.threads, dispatcher.pending())));
  RunWorkers workers(spec, dispatcher.plan(), options.simulate, exchange);
  workers.Start(threads - 1);
  workers.WorkHere();
  workers.Join();
  return dispatcher.Finish();
}

}  // namespace emaphm::workflow
