// emaphm prognose run|evaluate: track a unit's severity and predict its remaining useful life
// (libs/prognostics). This file only parses options, reads and writes files, and prints.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "cli_util.h"
#include "commands.h"
#include "emaphm/core/error.h"
#include "emaphm/core/json.h"
#include "emaphm/io/channel_map.h"
#include "emaphm/io/csv.h"
#include "emaphm/io/hdf5.h"
#include "emaphm/prognostics/report_json.h"
#include "emaphm/prognostics/run.h"
#include "emaphm/workflow/run_to_failure.h"

namespace emaphm::cli {

namespace {

namespace pg = emaphm::prognostics;

struct PrognoseArgs {
  std::string config;
  std::string data;
  std::string output;
  std::string format;
  std::string summary_json;
  std::optional<double> truth_eol;
  bool synthetic = false;
  std::string scenario;
  int runs = 100;
  std::optional<uint64_t> first_seed;
  int threads = 1;
  std::string json;
};

void PrintRun(const pg::PrognosisRun& r, const pg::PrognosticsConfig& c) {
  const auto& t = r.tracking;
  std::printf("%d measurements used, %d skipped, %d resamplings, %zu predictions\n", t.updates,
              t.skipped, t.resamplings, t.predictions.size());
  if (!t.predictions.empty()) {
    const pg::RulPrediction& last = t.predictions.back();
    const double lo = 0.5 - 0.5 * c.interval_probability, hi = 0.5 + 0.5 * c.interval_probability;
    std::printf(
        "at %.6g s: RUL median %.6g s, %.0f %% interval [%.6g, %.6g] s; end of life %.6g s\n",
        last.time, last.Median(), 100.0 * c.interval_probability, last.Quantile(lo),
        last.Quantile(hi), last.time + last.Median());
  }
  if (r.metrics) {
    const pg::TrajectoryMetrics& m = *r.metrics;
    std::printf("truth end of life %.6g s: PH %.6g s (%.3f of life), CRA %.3f, convergence %.3f\n",
                *r.truth_end_of_life, m.prognostic_horizon, m.prognostic_horizon_fraction,
                m.cumulative_relative_accuracy, m.convergence);
    for (const auto& p : m.alpha_lambda) {
      if (p.evaluated) {
        std::printf("  lambda %.2f: RA %.3f, P(alpha band) %.2f %s\n", p.lambda,
                    p.relative_accuracy, p.probability, p.pass ? "pass" : "fail");
      }
    }
  }
}

int RunRun(const PrognoseArgs& a) {
  const std::string format = a.output.empty() ? "" : TimeSeriesFormat(a.output, a.format, "-o");
  if (!a.output.empty()) RequireWritableDirectory(a.output, "-o");
  RequireWritableDirectory(a.summary_json, "--summary-json");
  const pg::PrognosticsConfig config = pg::LoadPrognosticsConfig(a.config);
  io::ApplyOptions load;
  load.nan_policy = io::NanPolicy::kKeep;  // windows without an estimate carry NaN: skipped
  const TimeSeries data = io::LoadTimeSeries(a.data, nullptr, load);
  const pg::PrognosisRun run = pg::RunPrognosis(config, data, a.data, a.truth_eol);
  nlohmann::json summary = pg::TrackingToJson(run.tracking, config, run.truth_end_of_life,
                                              run.metrics ? &*run.metrics : nullptr);
  summary["config"] = a.config;
  summary["input"] = a.data;
  if (!a.output.empty()) {
    TimeSeries out = pg::PredictionsToTimeSeries(run.tracking, pg::MakePrognoserModel(config));
    out.metadata()["input"] = a.data;
    out.metadata()["config"] = a.config;
    out.metadata()["version"] = EMAPHM_VERSION;
    if (format == "h5") {
      io::WriteTimeSeriesHdf5(a.output, out);
    } else {
      io::WriteTimeSeriesCsv(a.output, out);
    }
  }
  WriteJsonAtomically(a.summary_json, summary);
  PrintRun(run, config);
  if (!a.output.empty()) std::printf("wrote %s\n", a.output.c_str());
  std::printf("wrote %s\n", a.summary_json.c_str());
  return 0;
}

int RunEvaluate(const PrognoseArgs& a) {
  if (a.synthetic == !a.scenario.empty()) {
    throw InputError(
        "prognose evaluate: give either --synthetic (trajectories generated from the degradation "
        "laws) or --scenario RTF.yaml (simulated run-to-failure)");
  }
  RequireWritableDirectory(a.json, "--json");
  const pg::PrognosticsConfig config = pg::LoadPrognosticsConfig(a.config);
  nlohmann::json j;
  if (a.synthetic) {
    const uint64_t first_seed = a.first_seed.value_or(1);
    j = pg::EvaluationToJson(pg::EvaluateConfigSynthetic(config, a.runs, first_seed, a.threads),
                             config);
    j["first_seed"] = first_seed;
  } else {
    workflow::RtfScenario rtf = workflow::LoadRunToFailureScenario(a.scenario);
    if (a.first_seed) rtf.seed = *a.first_seed;
    j = workflow::RunToFailureToJson(
        workflow::EvaluateRunToFailure(config, rtf, a.runs, rtf.seed, a.threads), config, rtf);
  }
  j["config"] = a.config;
  WriteJsonAtomically(a.json, j);
  nlohmann::json brief = j;
  brief.erase("per_run");
  std::printf("%s", FormatJson(brief).c_str());
  return 0;
}

}  // namespace

void RegisterPrognose(CLI::App& app, int& exit_code) {
  auto* prog = app.add_subcommand("prognose", "prognostics: track degradation, predict RUL");
  prog->require_subcommand(1);
  auto args = std::make_shared<PrognoseArgs>();

  auto* run = prog->add_subcommand(
      "run", "track a severity series (diagnosis output or recorded) and predict the RUL");
  run->add_option("config", args->config, "prognostics config (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("data", args->data, "severity series (HDF5 or CSV)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("-o,--output", args->output, "prediction series (.h5 or .csv)");
  run->add_option("--format", args->format, "output format: h5 or csv (default: from -o)");
  run->add_option("--truth-eol", args->truth_eol, "true end of life [s]: adds the metrics");
  run->add_option("--summary-json", args->summary_json, "summary with the predictions (JSON)")
      ->required();
  run->callback([args, &exit_code] { exit_code = RunRun(*args); });

  auto* ev = prog->add_subcommand(
      "evaluate", "score the prognoser over many seeded trajectories with known end of life");
  ev->add_option("config", args->config, "prognostics config (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  ev->add_flag(
      "--synthetic", args->synthetic,
      "trajectories generated from the degradation laws (the config's evaluation section)");
  ev->add_option("--scenario", args->scenario,
                 "simulated run-to-failure scenario (RTF YAML: missions, health checks, end of "
                 "life)")
      ->check(CLI::ExistingFile);
  ev->add_option("--runs", args->runs, "number of trajectories")->check(CLI::Range(1, 10000000));
  ev->add_option("--first-seed", args->first_seed,
                 "seed of the first trajectory (--synthetic, default 1); with --scenario the "
                 "spec seed (default: the scenario's seed)");
  ev->add_option("--threads", args->threads, "worker threads (results do not depend on it)")
      ->check(CLI::Range(1, 1024));
  ev->add_option("--json", args->json, "report (JSON)")->required();
  ev->callback([args, &exit_code] { exit_code = RunEvaluate(*args); });
}

}  // namespace emaphm::cli
