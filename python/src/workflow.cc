// emaphm._core.design, .diagnose, .campaign and .prognose: the same library calls as the CLI's
// design_cmd.cc, diagnose_cmd.cc, campaign_cmd.cc and prognose_cmd.cc, returning Python values
// instead of printing and writing files.
#include <fmt/format.h>
#include <pybind11/stl.h>

#include <optional>
#include <thread>

#include "common.h"
#include "emaphm/core/enum_names.h"
#include "emaphm/core/error.h"
#include "emaphm/design/compiled_model.h"
#include "emaphm/design/measured.h"
#include "emaphm/design/report.h"
#include "emaphm/design/report_json.h"
#include "emaphm/diagnosis/calibration_file.h"
#include "emaphm/diagnosis/config.h"
#include "emaphm/diagnosis/diagnosis.h"
#include "emaphm/diagnosis/diagnosis_json.h"
#include "emaphm/ema/scenario_overrides.h"
#include "emaphm/io/channel_map.h"
#include "emaphm/prognostics/report_json.h"
#include "emaphm/prognostics/run.h"
#include "emaphm/workflow/campaign.h"
#include "emaphm/workflow/campaign_json.h"
#include "emaphm/workflow/campaign_run.h"
#include "emaphm/workflow/campaign_spec.h"
#include "emaphm/workflow/campaign_summary.h"
#include "emaphm/workflow/run_to_failure.h"

namespace emaphm::python {

namespace {

namespace dx = emaphm::diagnosis;
namespace pg = emaphm::prognostics;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

template <NamedEnum E>
E ParseChoice(const std::string& option, const std::string& value) {
  const auto v = ParseEnumName<E>(value);
  if (!v) {
    throw InputError(fmt::format("{}: unknown value '{}' (expected one of: {})", option, value,
                                 EnumChoices<E>()));
  }
  return *v;
}

// A TimeSeries copied from named 1-D arrays ("time" required) with their units.
TimeSeries SeriesFromArrays(const py::dict& arrays, const py::dict& units) {
  TimeSeries ts;
  if (!arrays.contains("time")) throw InputError("data: no 'time' array [s]");
  for (const auto& [key, value] : arrays) {
    const std::string name = py::str(key);
    const DoubleArray a = DoubleArray::ensure(value);
    if (!a || a.ndim() != 1) throw InputError(fmt::format("data: '{}' is not a 1-D array", name));
    std::vector<double> v(a.data(), a.data() + a.size());
    if (name == "time") {
      ts.time() = std::move(v);
      continue;
    }
    const std::string unit = units.contains(name) ? py::str(units[py::str(name)]) : py::str("");
    ts.Add(name, unit, "", std::move(v));
  }
  const std::string problem = ts.Validate();
  if (!problem.empty()) throw InputError("data: " + problem);
  return ts;
}

// ---- design ---------------------------------------------------------------------------------

py::object Analyze(const std::string& model_path, const std::vector<std::string>& analyses,
                   const std::vector<std::string>& measured,
                   const std::vector<std::string>& targets,
                   double operating_time_h, double horizon_h, int steps, double lead_time_h,
                   double budget_cost, double budget_weight_kg, double weight_false_alarm,
                   const std::string& method, bool lazy_greedy, bool sensors_as_tests) {
  design::AnalysisRequest q;
  for (const std::string& a : analyses) {
    if (a == "all") {
      q.analyses.clear();
      break;
    }
    q.analyses.push_back(ParseChoice<design::Analysis>("analyses", a));
  }
  q.targets = targets;
  q.operating_time_h = operating_time_h;
  q.horizon_h = horizon_h;
  q.steps = steps;
  q.lead_time_h = lead_time_h;
  q.budget_cost = budget_cost;
  q.budget_weight_kg = budget_weight_kg;
  q.weight_false_alarm = weight_false_alarm;
  q.method = ParseChoice<design::TradeMethod>("method", method);
  q.lazy_greedy = lazy_greedy;
  q.sensors_as_tests = sensors_as_tests;
  std::string json, table;
  CallWithoutGil([&](const std::function<void()>&) {
    const design::CompiledModel m = design::LoadAndCompile(model_path);
    if (measured.empty()) {
      json = design::ToJson(m, design::RunAnalyses(m, q)).dump();
      return;
    }
    const design::MeasuredFigures figures = design::LoadMeasuredFigures(measured);
    const double t_op =
        q.operating_time_h > 0 ? q.operating_time_h : m.model.settings.operating_time_h;
    const double lead =
        q.lead_time_h > 0 ? q.lead_time_h : m.model.settings.required_lead_time_h;
    const design::CompiledModel applied = design::ApplyMeasured(m, figures, t_op, lead);
    table = design::RenderMeasuredComparison(
        design::CompareMeasured(m, applied, figures, q.sensors_as_tests, lead), figures);
    json = design::ToJson(applied, design::RunAnalyses(applied, q)).dump();
  });
  py::object out = JsonToPython(json);
  if (!measured.empty()) out["measured_comparison"] = table;
  return out;
}

// ---- diagnose -------------------------------------------------------------------------------

std::shared_ptr<Result> DiagnoseRun(const std::string& config_path, const std::string& data_path,
                                    const py::dict& arrays, const py::dict& units,
                                    const std::string& calibration_path) {
  const dx::DiagnosisConfig config = dx::LoadDiagnosisConfig(config_path);
  std::unique_ptr<io::ChannelMap> map;
  if (config.channel_map)
    map = std::make_unique<io::ChannelMap>(io::ChannelMap::FromYaml(*config.channel_map));
  const dx::Calibration cal = dx::LoadConfigCalibration(config, calibration_path);
  io::ApplyOptions ao;
  ao.nan_policy = config.options.extract.skip_nan ? io::NanPolicy::kKeep : io::NanPolicy::kError;
  const std::string source = data_path.empty() ? "<arrays>" : data_path;
  std::optional<TimeSeries> given;
  if (data_path.empty()) given = SeriesFromArrays(arrays, units);
  auto result = std::make_shared<Result>();
  CallWithoutGil([&](const std::function<void()>&) {
    TimeSeries ts = data_path.empty()
                        ? (map ? io::ApplyChannelMap(*map, *given, source, ao) : std::move(*given))
                        : io::LoadTimeSeries(data_path, map.get(), ao);
    dx::ExtractOptions eo = config.options.extract;
    eo.source_name = source;
    const dx::SampleData d = dx::ExtractSamples(ts, config.options.signals, eo);
    const dx::DiagnosisResult res = dx::Diagnose(d, cal, config.options);
    result->series = dx::ResultToTimeSeries(res);
    result->series.metadata()["input"] = source;
    result->series.metadata()["config"] = config_path;
    result->series.metadata()["version"] = EMAPHM_VERSION;
    nlohmann::json summary = dx::SummaryToJson(res, cal);
    summary["input"] = source;
    summary["config"] = config_path;
    result->summary_json = summary.dump();
    std::string& r = result->report;
    r = fmt::format("{} windows over {:.1f} s\n", res.windows.size(), res.duration);
    for (const auto& e : res.events) {
      r += fmt::format("  {:<16} confirmed at {:.2f} s{}  max severity {:.4g}  confidence {:.2f}\n",
                       dx::ModeName(e.mode), e.confirmed_time,
                       e.cleared_time >= 0 ? fmt::format(", cleared at {:.2f} s", e.cleared_time)
                                           : std::string(" (active at end)"),
                       e.max_severity, e.max_confidence);
    }
    if (res.events.empty()) r += "  no detections\n";
  });
  return result;
}

// The per-run evaluation of `diagnose evaluate` (its -o report as JSON text): simulated runs of
// `scenario` (workflow::EvaluationCampaignOptions, as the CLI) and recorded runs `data`.
std::string DiagnoseEvaluate(const std::string& config_path, const std::string& scenario,
                             const std::vector<std::string>& data, int runs, uint64_t first_seed,
                             const std::vector<std::string>& sets,
                             const std::vector<std::string>& disperse,
                             const std::string& envelope, const std::vector<std::string>& draws,
                             const std::string& calibration_path, int threads) {
  const dx::DiagnosisConfig config = dx::LoadDiagnosisConfig(config_path);
  std::unique_ptr<io::ChannelMap> map;
  if (config.channel_map)
    map = std::make_unique<io::ChannelMap>(io::ChannelMap::FromYaml(*config.channel_map));
  workflow::DiagnosisSetup setup;
  setup.calibration = dx::LoadConfigCalibration(config, calibration_path);
  setup.options = config.options;
  setup.evaluation = config.evaluation;
  std::string why;
  if (!setup.evaluation.IsValid(&why)) throw InputError(config_path + ": evaluation: " + why);
  workflow::EvaluationPlan plan;
  if (!scenario.empty()) {
    plan.campaign = workflow::EvaluationCampaignOptions(scenario, runs, first_seed, threads, sets,
                                                        disperse, envelope, draws);
  } else if (!envelope.empty() || !draws.empty()) {
    throw InputError("diagnose.evaluate: envelope and draws apply to scenario runs");
  }
  plan.recorded = data;
  const auto load = [&](const std::string& path) {
    io::ApplyOptions ao;
    ao.nan_policy =
        config.options.extract.skip_nan ? io::NanPolicy::kKeep : io::NanPolicy::kError;
    workflow::RecordedRun run;
    run.series = io::LoadTimeSeries(path, map.get(), ao);
    dx::ExtractOptions eo = config.options.extract;
    eo.source_name = path;
    run.samples = dx::ExtractSamples(run.series, config.options.signals, eo);
    return run;
  };
  std::string json;
  CallWithoutGil([&](const std::function<void()>& check) {
    workflow::EvaluationSummary summary;
    ema::AttributeSetErrors(sets, [&] {
      summary = workflow::Evaluate(plan, setup, load,
                                   [&check](const workflow::Progress&) { check(); });
    });
    nlohmann::json j = workflow::EvaluationSummaryToJson(summary, setup.evaluation);
    j["config"] = config_path;
    json = j.dump();
  });
  return json;
}

// ---- campaign -------------------------------------------------------------------------------

py::dict CampaignRun(const std::string& spec_path, const std::string& store, int threads,
                     bool resume, int64_t max_runs) {
  const workflow::CampaignSpec spec = workflow::LoadCampaignSpec(spec_path);
  workflow::CampaignRunOptions o;
  o.threads =
      threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  o.resume = resume;
  o.max_runs = max_runs;
  workflow::CampaignRunSummary s;
  CallWithoutGil([&](const std::function<void()>& check) {
    o.progress = [&check](const workflow::CampaignProgress&) { check(); };
    s = workflow::RunFaultCampaign(spec, store, o);
  });
  py::dict by_status;
  for (const auto& e : EnumNames(workflow::RunStatus{})) {
    by_status[py::str(std::string(e.name))] = s.by_status[static_cast<int>(e.value)];
  }
  return py::dict(py::arg("store") = store, py::arg("planned") = s.planned,
                  py::arg("already_done") = s.already_done, py::arg("ran") = s.ran,
                  py::arg("wall_s") = s.wall_s, py::arg("threads") = o.threads,
                  py::arg("by_status") = by_status);
}

py::object CampaignSummary(const std::string& store, bool table) {
  std::string text;
  CallWithoutGil([&](const std::function<void()>&) {
    const workflow::CampaignSummary s = workflow::SummarizeStore(store);
    text = table ? workflow::CampaignSummaryTable(s) : workflow::CampaignSummaryToJson(s).dump();
  });
  return table ? py::object(py::str(text)) : JsonToPython(text);
}

// ---- prognose -------------------------------------------------------------------------------

std::shared_ptr<Result> PrognoseRun(const std::string& config_path, const std::string& data_path,
                                    const py::dict& arrays, const py::dict& units,
                                    std::optional<double> truth_eol) {
  const pg::PrognosticsConfig config = pg::LoadPrognosticsConfig(config_path);
  const std::string source = data_path.empty() ? "<arrays>" : data_path;
  std::optional<TimeSeries> given;
  if (data_path.empty()) given = SeriesFromArrays(arrays, units);
  auto result = std::make_shared<Result>();
  CallWithoutGil([&](const std::function<void()>&) {
    io::ApplyOptions load;
    load.nan_policy = io::NanPolicy::kKeep;
    const TimeSeries data =
        given ? std::move(*given) : io::LoadTimeSeries(data_path, nullptr, load);
    const pg::PrognosisRun run = pg::RunPrognosis(config, data, source, truth_eol);
    nlohmann::json summary = pg::TrackingToJson(run.tracking, config, run.truth_end_of_life,
                                                run.metrics ? &*run.metrics : nullptr);
    summary["config"] = config_path;
    summary["input"] = source;
    result->summary_json = summary.dump();
    result->series = pg::PredictionsToTimeSeries(run.tracking, pg::MakePrognoserModel(config));
    result->series.metadata()["input"] = source;
    result->series.metadata()["config"] = config_path;
    result->series.metadata()["version"] = EMAPHM_VERSION;
  });
  return result;
}

py::object PrognoseEvaluate(const std::string& config_path, bool synthetic,
                            const std::string& scenario, int runs,
                            std::optional<uint64_t> first_seed, int threads) {
  if (synthetic == !scenario.empty()) {
    throw InputError(
        "prognose evaluate: give either --synthetic (trajectories generated from the degradation "
        "laws) or --scenario RTF.yaml (simulated run-to-failure)");
  }
  if (runs < 1) throw InputError(fmt::format("runs: {} (at least 1)", runs));
  if (threads < 1) throw InputError(fmt::format("threads: {} (at least 1)", threads));
  const pg::PrognosticsConfig config = pg::LoadPrognosticsConfig(config_path);
  nlohmann::json j;
  CallWithoutGil([&](const std::function<void()>& check) {
    if (scenario.empty()) {
      const uint64_t seed = first_seed.value_or(1);
      j = pg::EvaluationToJson(pg::EvaluateConfigSynthetic(config, runs, seed, threads, check),
                               config);
      j["first_seed"] = seed;
    } else {
      workflow::RtfScenario rtf = workflow::LoadRunToFailureScenario(scenario);
      if (first_seed) rtf.seed = *first_seed;
      j = workflow::RunToFailureToJson(
          workflow::EvaluateRunToFailure(config, rtf, runs, rtf.seed, threads, check), config, rtf);
    }
    j["config"] = config_path;
  });
  return JsonToPython(j);
}

}  // namespace

void BindDesign(py::module_& m) {
  m.def("_analyze", &Analyze, py::arg("model"), py::arg("analyses"), py::arg("measured"),
        py::arg("targets"), py::arg("operating_time_h"), py::arg("horizon_h"), py::arg("steps"),
        py::arg("lead_time_h"), py::arg("budget_cost"), py::arg("budget_weight_kg"),
        py::arg("weight_false_alarm"), py::arg("method"), py::arg("lazy_greedy"),
        py::arg("sensors_as_tests"));
}

void BindDiagnose(py::module_& m) {
  m.def("_run", &DiagnoseRun, py::arg("config"), py::arg("path"), py::arg("arrays"),
        py::arg("units"), py::arg("calibration"));
  m.def(
      "_evaluate",
      [](const std::string& config, const std::string& scenario,
         const std::vector<std::string>& data, int runs, uint64_t first_seed,
         const std::vector<std::string>& sets, const std::vector<std::string>& disperse,
         const std::string& envelope, const std::vector<std::string>& draws,
         const std::string& calibration, int threads) {
        return JsonToPython(DiagnoseEvaluate(config, scenario, data, runs, first_seed, sets,
                                             disperse, envelope, draws, calibration, threads));
      },
      py::arg("config"), py::arg("scenario"), py::arg("data"), py::arg("runs"),
      py::arg("first_seed"), py::arg("sets"), py::arg("disperse"), py::arg("envelope"),
      py::arg("draws"), py::arg("calibration"), py::arg("threads"));
}

void BindCampaign(py::module_& m) {
  m.def("_run", &CampaignRun, py::arg("spec"), py::arg("store"), py::arg("threads"),
        py::arg("resume"), py::arg("max_runs"));
  m.def("_summary", &CampaignSummary, py::arg("store"), py::arg("table"));
}

void BindPrognose(py::module_& m) {
  m.def("_run", &PrognoseRun, py::arg("config"), py::arg("path"), py::arg("arrays"),
        py::arg("units"), py::arg("truth_eol"));
  m.def("_evaluate", &PrognoseEvaluate, py::arg("config"), py::arg("synthetic"),
        py::arg("scenario"), py::arg("runs"), py::arg("first_seed"), py::arg("threads"));
}

}  // namespace emaphm::python
