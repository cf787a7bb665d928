// In-process evaluation campaign for `emaphm diagnose evaluate --scenario`: simulates a
// scenario for many seeds (optionally with parameter dispersion) and diagnoses each run in
// memory, so many hours of healthy operation can be evaluated without writing gigabytes.
#include "diagnose_campaign.h"

#include <cmath>
#include <cstdio>

#include <fmt/format.h>

#include "cli_util.h"
#include "emaphm/core/error.h"
#include "emaphm/core/random.h"
#include "emaphm/ema/parameters.h"
#include "emaphm/ema/run.h"
#include "emaphm/ema/scenario.h"

namespace emaphm::cli {

namespace dx = emaphm::diagnosis;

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
    if (!(d.relative_sigma >= 0.0 && d.relative_sigma < 0.5)) {
      throw InputError(fmt::format("--disperse '{}': relative sigma must be in [0, 0.5)", s));
    }
    if (ema::BedParameterTable().Find(d.key) < 0) {
      throw InputError(fmt::format("--disperse '{}': unknown parameter '{}' (see `emaphm targets`)",
                                   s, d.key));
    }
    out.push_back(d);
  }
  return out;
}

dx::EvaluationTotals RunCampaign(const CampaignOptions& o, const dx::Calibration& cal,
                                 const dx::DiagnosisOptions& options,
                                 const dx::EvaluationOptions& eval, nlohmann::json* per_run) {
  const ema::Scenario nominal = ema::LoadScenarioFile(o.scenario, o.overrides);
  const auto& table = ema::BedParameterTable();
  dx::EvaluationTotals tot;
  Progress progress("diagnose evaluate");
  for (int r = 0; r < o.runs; ++r) {
    const uint64_t seed = o.first_seed + static_cast<uint64_t>(r);
    std::vector<std::string> sets = o.overrides;
    sets.push_back(fmt::format("seed={}", seed));
    nlohmann::json applied = nlohmann::json::object();
    for (const auto& d : o.dispersions) {
      RandomStream rs(seed, "dispersion." + d.key);
      const double v = table.Get(nominal.params, table.Find(d.key)) * (1.0 + d.relative_sigma * rs.Normal());
      sets.push_back(fmt::format("{}={:.17g}", d.key, v));
      applied[d.key] = v;
    }
    const ema::Scenario sc = ema::LoadScenarioFile(o.scenario, sets);
    const ema::RunResult run = ema::RunScenario(sc);
    if (!run.summary.sim.ok()) {
      throw std::runtime_error(fmt::format("{} seed {}: simulation failed: {}", o.scenario, seed,
                                           run.summary.sim.message));
    }
    dx::ExtractOptions eo = options.extract;
    eo.source_name = fmt::format("{} (seed {})", o.scenario, seed);
    const dx::SampleData d = dx::ExtractSamples(run.series, options.signals, eo);
    const dx::DiagnosisResult res = dx::Diagnose(d, cal, options);
    const dx::EvaluationTotals t = dx::EvaluateRun(res, run.series, options, eval);
    if (per_run != nullptr) {
      int alarms = 0;
      for (const auto& e : res.events) alarms += e.mode >= 0 ? 1 : 0;
      per_run->push_back({{"seed", seed}, {"dispersion", applied}, {"detections", alarms}});
    }
    tot.Merge(t);
    progress.Update(static_cast<double>(r + 1) / o.runs);
  }
  progress.Finish();
  return tot;
}

}  // namespace emaphm::cli
