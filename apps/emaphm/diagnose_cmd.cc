// emaphm diagnose calibrate|run|evaluate: model-based diagnosis (libs/diagnosis) on time-series
// files; evaluation campaigns in libs/workflow. This file only parses options, reads and writes
// files, and prints.
#include <fmt/format.h>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "cli_util.h"
#include "commands.h"
#include "emaphm/core/error.h"
#include "emaphm/core/json.h"
#include "emaphm/diagnosis/config.h"
#include "emaphm/diagnosis/diagnosis.h"
#include "emaphm/diagnosis/diagnosis_json.h"
#include "emaphm/io/channel_map.h"
#include "emaphm/io/csv.h"
#include "emaphm/io/hdf5.h"
#include "emaphm/workflow/campaign.h"
#include "emaphm/workflow/campaign_json.h"

namespace emaphm::cli {

namespace {

namespace dx = emaphm::diagnosis;

struct DiagnoseArgs {
  std::string config;
  std::vector<std::string> data;
  std::string output;
  std::string format;
  std::string summary_json;
  std::string calibration;
  std::string scenario;
  int runs = 1;
  uint64_t first_seed = 1;
  std::vector<std::string> sets;
  std::vector<std::string> disperse;
};

struct Loaded {
  dx::DiagnosisConfig config;
  std::unique_ptr<io::ChannelMap> map;
};

Loaded LoadConfig(const std::string& path) {
  Loaded l;
  l.config = dx::LoadDiagnosisConfig(path);
  if (l.config.channel_map) {
    l.map = std::make_unique<io::ChannelMap>(io::ChannelMap::FromYaml(*l.config.channel_map));
  }
  return l;
}

// Reads a data file (through the channel map if any) and extracts the diagnosis channels.
dx::SampleData LoadRun(const Loaded& l, const std::string& path, TimeSeries* raw) {
  io::ApplyOptions ao;
  ao.nan_policy = l.config.options.extract.skip_nan ? io::NanPolicy::kKeep : io::NanPolicy::kError;
  TimeSeries ts = io::LoadTimeSeries(path, l.map.get(), ao);
  dx::ExtractOptions eo = l.config.options.extract;
  eo.source_name = path;
  std::size_t skipped = 0;
  dx::SampleData d = dx::ExtractSamples(ts, l.config.options.signals, eo, &skipped);
  if (skipped > 0) {
    std::fprintf(stderr, "emaphm: warning: %s: skipped %zu rows with NaN samples\n", path.c_str(),
                 skipped);
  }
  if (raw != nullptr) *raw = std::move(ts);
  return d;
}

dx::Calibration LoadCalibration(const Loaded& l, const std::string& override_path) {
  const std::string path = override_path.empty() ? l.config.calibration_path : override_path;
  if (path.empty()) {
    throw InputError(SourceMark{l.config.source, 0, 0}, "calibration",
                     "no calibration file: set 'calibration:' in the config or pass "
                     "--calibration (write one with 'emaphm diagnose calibrate')");
  }
  return dx::CalibrationFromJson(ReadJsonFile(path), path);
}

std::string OutputFormat(const std::string& output, const std::string& format) {
  if (!format.empty()) {
    if (format == "h5" || format == "hdf5") return "h5";
    if (format == "csv") return "csv";
    throw InputError(fmt::format("--format: unknown format '{}' (expected h5 or csv)", format));
  }
  const auto dot = output.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : output.substr(dot + 1);
  if (ext == "h5" || ext == "hdf5") return "h5";
  if (ext == "csv") return "csv";
  throw InputError(fmt::format(
      "-o {}: cannot tell the format from the extension (use .h5 or .csv, or --format)", output));
}

int RunCalibrate(const DiagnoseArgs& a) {
  const Loaded l = LoadConfig(a.config);
  std::vector<dx::SampleData> runs;
  for (const auto& p : a.data) runs.push_back(LoadRun(l, p, nullptr));
  dx::Calibration cal;
  const dx::CalibrationSummary summary =
      dx::Calibrate(runs, l.config.model, l.config.options, &cal);
  if (!summary.converged()) {
    std::fprintf(stderr, "emaphm: error: calibration did not converge (%s); nothing written\n",
                 summary.BriefReport().c_str());
    return 1;
  }
  nlohmann::json j = dx::CalibrationToJson(cal);
  j["healthy_files"] = a.data;
  WriteJsonAtomically(a.output, j);
  const auto& m = cal.model;
  std::printf("calibrated on %zu run(s), %.1f s, %d bins, %d windows\n", runs.size(),
              cal.healthy_seconds, cal.fit.bins, cal.healthy_windows);
  std::printf("  k_t %.5g N*m/A  R_ref %.5g ohm  P_0 %.4g W  tau_c %.4g N*m  b %.4g N*m*s/rad\n",
              m.torque_constant, m.resistance_ref, m.bus_power_offset, m.coulomb, m.viscous);
  std::printf("  J %.4g kg*m^2  eta_d %.4f  eta_b %.4f  s %.6g m/rad  x_0 %.5g m\n", m.inertia,
              m.efficiency_drive, m.efficiency_back, m.Scale(), m.position_offset);
  std::printf("  eta_d tracker reference %.4f (0 = not identified on the healthy runs)\n",
              m.efficiency_drive_tracked_ref);
  std::printf("  fit R^2: torque %.5f  power %.5f  position %.7f\n", cal.fit.r2_torque,
              cal.fit.r2_power, cal.fit.r2_position);
  std::printf("  fit RMS: torque %.4g N*m  power %.4g W  position %.4g m\n", cal.fit.rms_torque,
              cal.fit.rms_power, cal.fit.rms_position);
  for (int i = 0; i < dx::kNumIndicators; ++i) {
    std::printf("  threshold %-8s %.4g %s (healthy mean %.3g, sd %.3g, max|dev| %.3g)\n",
                dx::IndicatorName(i), cal.thresholds.h[i], dx::IndicatorUnit(i),
                cal.healthy[i].mean, cal.healthy[i].stddev, cal.healthy[i].max_abs_deviation);
  }
  std::printf("wrote %s\n", a.output.c_str());
  return 0;
}

int RunRun(const DiagnoseArgs& a) {
  const Loaded l = LoadConfig(a.config);
  const dx::Calibration cal = LoadCalibration(l, a.calibration);
  const std::string fmt_out = OutputFormat(a.output, a.format);
  if (a.data.size() != 1) throw InputError("diagnose run takes exactly one data file");
  const dx::SampleData d = LoadRun(l, a.data[0], nullptr);
  dx::DiagnosisResult res = dx::Diagnose(d, cal, l.config.options);
  TimeSeries out = dx::ResultToTimeSeries(res);
  out.metadata()["input"] = a.data[0];
  out.metadata()["config"] = a.config;
  out.metadata()["version"] = EMAPHM_VERSION;
  nlohmann::json summary = dx::SummaryToJson(res, cal);
  summary["input"] = a.data[0];
  summary["config"] = a.config;
  if (fmt_out == "h5") {
    io::WriteTimeSeriesHdf5(a.output, out);
  } else {
    io::WriteTimeSeriesCsv(a.output, out);
  }
  if (!a.summary_json.empty()) WriteJsonAtomically(a.summary_json, summary);
  std::printf("%zu windows over %.1f s\n", res.windows.size(), res.duration);
  for (const auto& e : res.events) {
    std::printf("  %-16s confirmed at %.2f s%s  max severity %.4g  confidence %.2f\n",
                dx::ModeName(e.mode), e.confirmed_time,
                e.cleared_time >= 0 ? fmt::format(", cleared at {:.2f} s", e.cleared_time).c_str()
                                    : " (active at end)",
                e.max_severity, e.max_confidence);
  }
  if (res.events.empty()) std::printf("  no detections\n");
  std::printf("wrote %s\n", a.output.c_str());
  return 0;
}

int RunEvaluate(const DiagnoseArgs& a) {
  const Loaded l = LoadConfig(a.config);
  workflow::DiagnosisSetup setup;
  setup.calibration = LoadCalibration(l, a.calibration);
  setup.options = l.config.options;
  setup.evaluation = l.config.evaluation;
  std::string err;
  if (!setup.evaluation.IsValid(&err))
    throw InputError(SourceMark{a.config, 0, 0}, "evaluation", err);
  workflow::EvaluationPlan plan;
  if (!a.scenario.empty()) {
    workflow::CampaignOptions co;
    co.scenario = a.scenario;
    co.runs = a.runs;
    co.first_seed = a.first_seed;
    co.overrides = a.sets;
    co.dispersions = workflow::ParseDispersions(a.disperse);
    plan.campaign = co;
  }
  if (a.scenario.empty() && a.data.empty()) {
    throw InputError("diagnose evaluate needs data files or --scenario");
  }
  plan.recorded = a.data;
  Progress simulated("diagnose evaluate"), recorded("diagnose evaluate");
  const auto progress = [&](const workflow::Progress& p) {
    (p.stage == "simulated" ? simulated : recorded).Update(static_cast<double>(p.done) / p.total);
  };
  const auto load = [&l](const std::string& path) {
    workflow::RecordedRun run;
    run.samples = LoadRun(l, path, &run.series);
    return run;
  };
  const workflow::EvaluationSummary summary = workflow::Evaluate(plan, setup, load, progress);
  simulated.Finish();
  recorded.Finish();
  nlohmann::json j = workflow::EvaluationSummaryToJson(summary, setup.evaluation);
  j["config"] = a.config;
  if (!a.output.empty()) WriteJsonAtomically(a.output, j);
  nlohmann::json brief = j;
  brief.erase("runs_detail");
  std::printf("%s", FormatJson(brief).c_str());
  return 0;
}

}  // namespace

void RegisterDiagnose(CLI::App& app, int& exit_code) {
  auto* diag = app.add_subcommand("diagnose", "model-based diagnosis: calibrate, run, evaluate");
  diag->require_subcommand(1);
  auto args = std::make_shared<DiagnoseArgs>();

  auto* cal = diag->add_subcommand(
      "calibrate", "fit the reduced model's nominal parameters and thresholds to healthy runs");
  cal->add_option("config", args->config, "diagnosis config (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  cal->add_option("data", args->data, "healthy runs (HDF5 or CSV)")
      ->required()
      ->check(CLI::ExistingFile);
  cal->add_option("-o,--output", args->output, "calibration file to write (JSON)")->required();
  cal->callback([args, &exit_code] { exit_code = RunCalibrate(*args); });

  auto* run = diag->add_subcommand("run",
                                   "diagnose one run: per-window estimates, detections, "
                                   "isolated mode and severity");
  run->add_option("config", args->config, "diagnosis config (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("data", args->data, "run to diagnose (HDF5 or CSV)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("-o,--output", args->output, "per-window results (.h5 or .csv)")->required();
  run->add_option("--format", args->format, "output format: h5 or csv (default: from -o)");
  run->add_option("--summary-json", args->summary_json, "write the summary as JSON");
  run->add_option("--calibration", args->calibration, "calibration file (overrides the config)");
  run->callback([args, &exit_code] { exit_code = RunRun(*args); });

  auto* ev = diag->add_subcommand(
      "evaluate",
      "run the diagnosis over runs with fault-truth channels and report severity "
      "RMSE, detection delay, false-alarm and missed-detection rates, confusion matrix");
  ev->add_option("config", args->config, "diagnosis config (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  ev->add_option("data", args->data, "runs with truth (HDF5 or CSV)")->check(CLI::ExistingFile);
  ev->add_option("--scenario", args->scenario,
                 "also simulate this scenario in memory for --runs seeds and evaluate each run")
      ->check(CLI::ExistingFile);
  ev->add_option("--runs", args->runs, "number of seeded runs of --scenario")
      ->check(CLI::Range(1, 1000000));
  ev->add_option("--first-seed", args->first_seed, "seed of the first run of --scenario");
  ev->add_option("--set", args->sets, "scenario override key=value (repeatable)");
  ev->add_option("--disperse", args->disperse,
                 "parameter dispersion key=relative_sigma per run (repeatable)");
  ev->add_option("-o,--output", args->output, "write the report as JSON");
  ev->add_option("--calibration", args->calibration, "calibration file (overrides the config)");
  ev->callback([args, &exit_code] { exit_code = RunEvaluate(*args); });
}

}  // namespace emaphm::cli
