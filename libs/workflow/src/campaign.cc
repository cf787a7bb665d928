#include "emaphm/workflow/campaign.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <thread>

#include "emaphm/core/error.h"
#include "emaphm/core/random.h"
#include "emaphm/ema/parameters.h"
#include "emaphm/ema/run.h"
#include "emaphm/ema/scenario.h"
#include "emaphm/ema/scenario_overrides.h"

namespace emaphm::workflow {

namespace dx = emaphm::diagnosis;

namespace {

bool SigmaInRange(double s) { return s >= 0.0 && s < 0.5; }

// Diagnoses one run and evaluates it against its truth channels.
dx::EvaluationTotals DiagnoseAndEvaluate(const TimeSeries& series, const dx::SampleData& samples,
                                         const DiagnosisSetup& setup, int* detections) {
  const dx::DiagnosisResult res = dx::Diagnose(samples, setup.calibration, setup.options);
  if (detections != nullptr) *detections = static_cast<int>(res.events.size());
  return dx::EvaluateRun(res, series, setup.options, setup.evaluation);
}

}  // namespace

std::vector<Dispersion> ParseDispersions(const std::vector<std::string>& specs) {
  std::vector<Dispersion> out;
  for (const auto& s : specs) {
    const auto eq = s.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw InputError(fmt::format("--disperse '{}': expected KEY=RELATIVE_SIGMA", s));
    }
    Dispersion d;
    d.key = s.substr(0, eq);
    try {
      std::size_t used = 0;
      d.relative_sigma = std::stod(s.substr(eq + 1), &used);
      if (used != s.size() - eq - 1) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      throw InputError(fmt::format("--disperse '{}': '{}' is not a number", s, s.substr(eq + 1)));
    }
    if (!SigmaInRange(d.relative_sigma)) {
      throw InputError(fmt::format("--disperse '{}': relative sigma must be in [0, 0.5)", s));
    }
    if (ema::BedParameterTable().Find(d.key) < 0) {
      throw InputError(
          fmt::format("--disperse '{}': unknown parameter '{}' (see `emaphm targets`)", s, d.key));
    }
    out.push_back(d);
  }
  return out;
}

bool CampaignOptions::IsValid(std::string* error) const {
  const auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (scenario.empty()) return fail("campaign: no scenario file");
  if (runs < 1) return fail("campaign: runs must be >= 1");
  if (threads < 1 || threads > 1024) return fail("campaign: threads must be in [1, 1024]");
  for (const Dispersion& d : dispersions) {
    if (!SigmaInRange(d.relative_sigma)) {
      return fail("campaign: relative sigma of '" + d.key + "' must be in [0, 0.5)");
    }
    if (ema::BedParameterTable().Find(d.key) < 0) {
      return fail("campaign: unknown parameter '" + d.key + "'");
    }
  }
  return !envelope || envelope->IsValid(error);
}

CampaignOptions EvaluationCampaignOptions(const std::string& scenario, int runs,
                                          uint64_t first_seed, int threads,
                                          const std::vector<std::string>& sets,
                                          const std::vector<std::string>& dispersions,
                                          const std::string& envelope_path,
                                          const std::vector<std::string>& draws) {
  ema::CheckSetArguments(sets);
  CampaignOptions co;
  co.scenario = scenario;
  co.runs = runs;
  co.first_seed = first_seed;
  co.threads = threads;
  co.overrides = sets;
  co.dispersions = ParseDispersions(dispersions);
  if (!envelope_path.empty()) {
    co.envelope = LoadDutyCycleEnvelope(envelope_path);
    for (const auto& d : ParseRangeDraws(draws)) co.envelope->ranges.push_back(d);
  } else if (!draws.empty()) {
    throw InputError("diagnose evaluate: --draw needs --envelope");
  }
  return co;
}

bool EvaluationPlan::IsValid(std::string* error) const {
  if (!campaign && recorded.empty()) {
    if (error != nullptr) *error = "an evaluation needs recorded runs or a campaign";
    return false;
  }
  return !campaign || campaign->IsValid(error);
}

std::vector<Unit> DrawUnits(const CampaignOptions& o) {
  const ema::Scenario nominal = ema::LoadScenarioFile(o.scenario, o.overrides);
  const auto& table = ema::BedParameterTable();
  std::vector<Unit> units;
  units.reserve(static_cast<std::size_t>(std::max(o.runs, 0)));
  for (int r = 0; r < o.runs; ++r) {
    Unit u;
    u.index = r;
    u.seed = o.first_seed + static_cast<uint64_t>(r);
    for (const Dispersion& d : o.dispersions) {
      RandomStream rs(u.seed, "dispersion." + d.key);
      const double v =
          table.Get(nominal.params, table.Find(d.key)) * (1.0 + d.relative_sigma * rs.Normal());
      u.parameters.emplace_back(d.key, v);
    }
    if (o.envelope) u.duty_cycle = DrawDutyCycle(*o.envelope, u.seed, nominal.sim.duration);
    units.push_back(std::move(u));
  }
  return units;
}

UnitSimulator ScenarioFileSimulator(const CampaignOptions& options) {
  auto runner = std::make_shared<const ema::ScenarioRunner>(
      ema::LoadScenarioFile(options.scenario, options.overrides));
  return [runner, options](const Unit& u) {
    const std::string& name = options.scenario;
    std::shared_ptr<const ema::ScenarioRunner> own = runner;
    if (!u.duty_cycle.overrides.empty()) {
      std::vector<std::string> sets = options.overrides;
      sets.insert(sets.end(), u.duty_cycle.overrides.begin(), u.duty_cycle.overrides.end());
      own = std::make_shared<const ema::ScenarioRunner>(ema::LoadScenarioFile(name, sets));
    }
    ema::RunSetup setup = own->scenario().run;
    setup.seed = u.seed;
    for (const auto& [key, value] : u.parameters) setup.parameters.push_back({key, value});
    std::string why;
    if (!own->ValidateRunSetup(setup, &why)) {
      throw InputError(fmt::format("{} seed {}: {}", name, u.seed, why));
    }
    ema::RunResult run = own->Run(setup);
    if (!run.summary.sim.ok()) {
      throw std::runtime_error(
          fmt::format("{} seed {}: simulation failed: {}", name, u.seed, run.summary.sim.message));
    }
    return std::move(run.series);
  };
}

EvaluationSummary RunCampaign(const CampaignOptions& options, const DiagnosisSetup& setup,
                              const ProgressCallback& progress, UnitSimulator simulate) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError(why);
  if (!simulate) simulate = ScenarioFileSimulator(options);
  const std::vector<Unit> units = DrawUnits(options);
  const std::size_t n = units.size();
  std::vector<std::optional<UnitResult>> results(n);
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex progress_mutex;
  int done = 0;
  const auto work = [&] {
    for (std::size_t i = next++; i < n && !failed; i = next++) {
      const Unit& u = units[i];
      try {
        const TimeSeries series = simulate(u);
        dx::ExtractOptions eo = setup.options.extract;
        eo.source_name = fmt::format("{} (seed {})", options.scenario, u.seed);
        const dx::SampleData samples = dx::ExtractSamples(series, setup.options.signals, eo);
        UnitResult r;
        r.unit = u;
        r.totals = DiagnoseAndEvaluate(series, samples, setup, &r.detections);
        results[i] = std::move(r);
        if (progress) {  // may throw (an interrupt from the Python caller's thread)
          const std::lock_guard<std::mutex> lock(progress_mutex);
          progress({"simulated", ++done, options.runs});
        }
      } catch (...) {
        errors[i] = std::current_exception();
        failed = true;
      }
    }
  };
  const int threads = static_cast<int>(std::min<std::size_t>(
      static_cast<std::size_t>(std::max(options.threads, 1)), std::max<std::size_t>(n, 1)));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  EvaluationSummary out;
  for (std::optional<UnitResult>& r : results) {  // in unit order: the same sums on any threads
    out.totals.Merge(r->totals);
    out.units.push_back(std::move(*r));
  }
  return out;
}

EvaluationSummary Evaluate(const EvaluationPlan& plan, const DiagnosisSetup& setup,
                           const RecordedRunLoader& load, const ProgressCallback& progress,
                           UnitSimulator simulate) {
  std::string why;
  if (!plan.IsValid(&why)) throw InputError(why);
  EvaluationSummary out;
  if (plan.campaign) out = RunCampaign(*plan.campaign, setup, progress, std::move(simulate));
  const int total = static_cast<int>(plan.recorded.size());
  for (int i = 0; i < total; ++i) {
    const std::string& name = plan.recorded[static_cast<std::size_t>(i)];
    const RecordedRun run = load(name);
    RecordedResult r;
    r.name = name;
    r.totals = DiagnoseAndEvaluate(run.series, run.samples, setup, nullptr);
    out.totals.Merge(r.totals);
    out.recorded.push_back(std::move(r));
    if (progress) progress({"recorded", i + 1, total});
  }
  return out;
}

}  // namespace emaphm::workflow
