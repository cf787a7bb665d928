// emaphm diagnose calibrate|run|evaluate: model-based diagnosis (libs/diagnosis) on time-series
// files; evaluation campaigns in libs/workflow. This file only parses options, reads and writes
// files, and prints.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli_util.h"
#include "commands.h"
#include "emaphm/core/error.h"
#include "emaphm/core/json.h"
#include "emaphm/diagnosis/calibration_file.h"
#include "emaphm/diagnosis/config.h"
#include "emaphm/diagnosis/diagnosis.h"
#include "emaphm/diagnosis/diagnosis_json.h"
#include "emaphm/diagnosis/evaluation.h"
#include "emaphm/ema/scenario_overrides.h"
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
  std::string run_data;  // diagnose run: exactly one file
  std::string output;
  std::string format;
  std::string summary_json;
  std::string calibration;
  std::string scenario;
  int runs = 1;
  uint64_t first_seed = 1;
  std::vector<std::string> sets;
  std::vector<std::string> disperse;
  std::string envelope;            // evaluate --envelope
  std::vector<std::string> draws;  // evaluate --draw KEY=LO:HI
  bool allow_faults = false;
  bool json_stdout = false;  // diagnose evaluate --json
  int threads = 1;           // diagnose evaluate --threads
};

struct Loaded {
  dx::DiagnosisConfig config;
  std::unique_ptr<io::ChannelMap> map;
};

Loaded LoadConfig(const std::string& path) {
  RequireFileKind(path, FileKind::kYaml, "a diagnosis config (YAML)");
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
  return dx::LoadConfigCalibration(l.config, override_path);
}

// Calibration on a run with an active fault sets thresholds that hide that fault: refuse such
// runs (the simulator's fault-truth channels say so) unless the user insists.
void CheckHealthy(const std::string& path, const TimeSeries& ts, bool allow_faults) {
  const std::vector<dx::ActiveFault> active = dx::ActiveFaults(ts);
  if (active.empty()) return;
  std::string list;
  for (const auto& f : active) {
    list += fmt::format("{}{} = {:g} from t = {:g} s", list.empty() ? "" : "; ", f.channel, f.value,
                        f.first_time);
  }
  const std::string msg = fmt::format(
      "{}: not a healthy run: {} fault-truth channel(s) active ({}); calibrating on it would set "
      "thresholds that hide the fault",
      path, active.size(), list);
  if (!allow_faults) throw InputError(msg + " (--allow-faults to calibrate anyway)");
  std::fprintf(stderr, "emaphm: WARNING: %s\n", msg.c_str());
}

// A calibrated parameter far from the config's nominal value means the training data are not
// those of a healthy unit of this design (or the config does not describe it).
void WarnFarFromNominal(const dx::ReducedModelParams& nominal, const dx::ReducedModelParams& m) {
  struct Item {
    const char* name;
    double nominal, value, tolerance;
  };
  const Item items[] = {{"torque_constant", nominal.torque_constant, m.torque_constant, 0.1},
                        {"resistance_ref", nominal.resistance_ref, m.resistance_ref, 0.3}};
  for (const Item& it : items) {
    const double rel = it.value / it.nominal - 1.0;
    if (std::abs(rel) > it.tolerance) {
      std::fprintf(stderr,
                   "emaphm: WARNING: calibrated %s %.4g is %+.0f%% from the config's %.4g (more "
                   "than %.0f%%): are the runs healthy, and does the config describe this unit?\n",
                   it.name, it.value, 100.0 * rel, it.nominal, 100.0 * it.tolerance);
    }
  }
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
  RefuseToOverwriteInput("-o", a.output, a.data);
  RefuseToOverwriteInput("-o", a.output, {a.config});
  std::vector<dx::SampleData> runs;
  for (const auto& p : a.data) {
    TimeSeries raw;
    runs.push_back(LoadRun(l, p, &raw));
    CheckHealthy(p, raw, a.allow_faults);
  }
  dx::Calibration cal;
  const dx::CalibrationSummary summary =
      dx::Calibrate(runs, l.config.model, l.config.options, &cal);
  if (!summary.converged()) {
    std::fprintf(stderr, "emaphm: error: calibration did not converge (%s); nothing written\n",
                 summary.BriefReport().c_str());
    return 1;
  }
  WarnFarFromNominal(l.config.model, cal.model);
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
  std::printf("  drivetrain compliance %.4g m/N (stiffness %.4g N/m)\n", m.compliance,
              m.compliance > 0.0 ? 1.0 / m.compliance : INFINITY);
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
  RefuseToOverwriteInput("-o", a.output, {a.run_data, a.config});
  RefuseToOverwriteInput("--summary-json", a.summary_json, {a.run_data, a.config, a.output});
  const dx::SampleData d = LoadRun(l, a.run_data, nullptr);
  dx::DiagnosisResult res = dx::Diagnose(d, cal, l.config.options);
  TimeSeries out = dx::ResultToTimeSeries(res);
  out.metadata()["input"] = a.run_data;
  out.metadata()["config"] = a.config;
  out.metadata()["version"] = EMAPHM_VERSION;
  nlohmann::json summary = dx::SummaryToJson(res, cal);
  summary["input"] = a.run_data;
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

// "0.75" or "-" for a JSON null / absent number.
std::string Num(const nlohmann::json& j, const char* fmt_spec) {
  if (!j.is_number()) return "-";
  return fmt::format(fmt::runtime(fmt_spec), j.get<double>());
}

// The evaluation's headline figures, one line per mode (the JSON report has everything).
void PrintEvaluation(const nlohmann::json& j) {
  const auto& fa = j["false_alarms"];
  std::printf("evaluated %d run(s): %.3g h of operation, %.3g h of it fault-free\n",
              j.value("runs", 0), j.value("simulated_hours", 0.0), j.value("healthy_hours", 0.0));
  std::printf("  %-16s %14s %10s %14s %22s %22s\n", "mode", "false alarms/h", "detected",
              "delay s", "severity RMSE % FS", "tracked severity");
  std::printf("  %-16s %14s %10s %14s %22s %22s\n", "", "(fault-free)", "onsets",
              "median / mean", "mild / moderate-severe", "mild / moderate-severe");
  for (const char* m : {"winding_short", "bearing_wear", "position_sensor"}) {
    const auto& dd = j["detection_delay"][m];
    const auto& sv = j["severity"][m];
    const int onsets = dd.value("onsets", 0), missed = dd.value("missed", 0);
    auto pair = [&sv](const char* mild, const char* severe) {
      return fmt::format("{} / {}", Num(sv[mild], "{:.1f}"), Num(sv[severe], "{:.1f}"));
    };
    std::printf("  %-16s %14s %10s %14s %22s %22s\n", m, Num(fa[m]["per_hour"], "{:.3g}").c_str(),
                fmt::format("{}/{}", onsets - missed, onsets).c_str(),
                fmt::format("{} / {}", Num(dd["all"]["median_s"], "{:.2f}"),
                            Num(dd["all"]["mean_s"], "{:.2f}"))
                    .c_str(),
                pair("rmse_mild_pct_fs", "rmse_moderate_severe_pct_fs").c_str(),
                pair("rmse_mild_tracked_pct_fs", "rmse_moderate_severe_tracked_pct_fs").c_str());
  }
  const auto& any = fa["any_mode_in_healthy_time"];
  std::printf(
      "  any mode in fault-free time: %d false alarm(s) in %.3g h (%s per hour, exact 95 %% upper "
      "bound %s)\n",
      any.value("count", 0), any.value("healthy_hours", 0.0), Num(any["per_hour"], "{:.3g}").c_str(),
      Num(any["per_hour_upper_95"], "{:.3g}").c_str());
  const auto& iso = j["isolation"];
  std::printf("  isolation: %d of %d detected single-fault windows correct (%s %%)\n",
              iso.value("correct_windows", 0), iso.value("detected_windows", 0),
              iso["accuracy_of_detected"].is_number()
                  ? fmt::format("{:.1f}", 100.0 * iso["accuracy_of_detected"].get<double>()).c_str()
                  : "-");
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
    RequireFileKind(a.scenario, FileKind::kYaml, "a scenario (YAML)");
    plan.campaign = workflow::EvaluationCampaignOptions(a.scenario, a.runs, a.first_seed, a.threads,
                                                        a.sets, a.disperse, a.envelope, a.draws);
  }
  if (a.scenario.empty() && !a.envelope.empty()) {
    throw InputError("diagnose evaluate: --envelope draws the duty cycles of --scenario runs");
  }
  if (a.scenario.empty() && a.data.empty()) {
    throw InputError("diagnose evaluate needs data files or --scenario");
  }
  plan.recorded = a.data;
  if (!a.scenario.empty()) {
    std::fprintf(stderr, "diagnose evaluate: simulating and diagnosing %d run(s) of %s%s\n", a.runs,
                 a.scenario.c_str(), StderrIsTerminal() ? "" : " (progress shown on a terminal)");
  }
  Progress simulated("diagnose evaluate"), recorded("diagnose evaluate");
  const auto progress = [&](const workflow::Progress& p) {
    (p.stage == "simulated" ? simulated : recorded).Update(static_cast<double>(p.done) / p.total);
  };
  const auto load = [&l](const std::string& path) {
    workflow::RecordedRun run;
    run.samples = LoadRun(l, path, &run.series);
    return run;
  };
  workflow::EvaluationSummary summary;
  ema::AttributeSetErrors(a.sets,
                          [&] { summary = workflow::Evaluate(plan, setup, load, progress); });
  simulated.Finish();
  recorded.Finish();
  nlohmann::json j = workflow::EvaluationSummaryToJson(summary, setup.evaluation);
  j["config"] = a.config;
  if (!a.output.empty()) WriteJsonAtomically(a.output, j);
  if (a.json_stdout) {
    nlohmann::json brief = j;
    brief.erase("runs_detail");
    std::printf("%s", FormatJson(brief).c_str());
  } else {
    PrintEvaluation(j);
    std::printf(a.output.empty() ? "full report: -o FILE.json (or --json for stdout)\n"
                                 : "wrote %s (full report, JSON)\n",
                a.output.c_str());
  }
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
  cal->add_flag("--allow-faults", args->allow_faults,
                "calibrate even on runs whose fault-truth channels show an active fault");
  cal->callback([args, &exit_code] { exit_code = RunCalibrate(*args); });

  auto* run = diag->add_subcommand("run",
                                   "diagnose one run: per-window estimates, detections, "
                                   "isolated mode and severity");
  run->add_option("config", args->config, "diagnosis config (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("data", args->run_data, "run to diagnose (HDF5 or CSV)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("-o,--output", args->output, "per-window results (.h5 or .csv)")->required();
  run->add_option("--format", args->format,
                  "output format: h5 or csv (hdf5 = h5; default: from the -o extension)");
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
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  ev->add_option("--first-seed", args->first_seed, "seed of the first run of --scenario")
      ->capture_default_str();
  ev->add_option("--threads", args->threads,
                 "simulate and diagnose this many --scenario runs at once (the report is the "
                 "same bytes whatever the number)")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  ev->add_option("--set", args->sets, "scenario override key=value (repeatable)");
  ev->add_option("--disperse", args->disperse,
                 "parameter dispersion key=relative_sigma per run (repeatable)");
  ev->add_option("--envelope", args->envelope,
                 "draw each --scenario run's duty cycle from this envelope (YAML)")
      ->check(CLI::ExistingFile);
  ev->add_option("--draw", args->draws,
                 "with --envelope: also draw scenario key KEY uniformly in [LO, HI] per run, "
                 "KEY=LO:HI (repeatable; e.g. a fault's severity)");
  ev->add_option("-o,--output", args->output, "write the full report as JSON");
  ev->add_flag("--json", args->json_stdout,
               "print the report as JSON on stdout instead of the summary table");
  ev->add_option("--calibration", args->calibration, "calibration file (overrides the config)");
  ev->callback([args, &exit_code] { exit_code = RunEvaluate(*args); });
}

}  // namespace emaphm::cli
