// `emaphm design analyze|graph|check|synth`: PHM design model (FMECA extended for PHM).
// Parses options, calls libs/design, prints. Definitions: docs/design-model.md.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "emaphm/core/atomic_file.h"
#include "emaphm/core/error.h"
#include "emaphm/design/graph.h"
#include "emaphm/design/measured.h"
#include "emaphm/design/report.h"
#include "emaphm/design/synth.h"
#include "emaphm/workflow/simulator_links.h"
#include "graph_svg.h"

namespace emaphm::cli {

namespace {

using namespace emaphm::design;

void Emit(const std::string& out_path, const std::string& text) {
  if (out_path.empty()) {
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fflush(stdout);
  } else {
    WriteFileAtomically(out_path, text);
  }
}

/// The accepted names of a NamedEnum, in table order, for CLI::IsMember.
template <NamedEnum E>
std::vector<std::string> Names() {
  std::vector<std::string> out;
  for (const auto& entry : EnumNames(E{})) out.emplace_back(entry.name);
  return out;
}

template <NamedEnum E>
E Parsed(const std::string& name) {
  return *ParseEnumName<E>(name);  // CLI::IsMember(Names<E>()) accepted it
}

struct AnalyzeArgs {
  std::string model;
  std::vector<std::string> analyses{"all"};
  std::string format = "table";
  std::string output;
  std::string method = "auto";
  bool plain_greedy = false;
  bool no_sensor_tests = false;
  std::vector<std::string> measured;  ///< campaign summary / prognostics evaluation JSONs
  AnalysisRequest request;
};

int RunAnalyze(AnalyzeArgs a) {
  const CompiledModel m = LoadAndCompile(a.model);
  for (const std::string& x : a.analyses) {
    if (x == "all") {
      a.request.analyses.clear();
      break;
    }
    a.request.analyses.push_back(Parsed<Analysis>(x));
  }
  a.request.method = Parsed<TradeMethod>(a.method);
  a.request.lazy_greedy = !a.plain_greedy;
  a.request.sensors_as_tests = !a.no_sensor_tests;
  if (a.measured.empty()) {
    Emit(a.output, Render(m, RunAnalyses(m, a.request), Parsed<ReportFormat>(a.format)));
    return 0;
  }
  const MeasuredFigures figures = LoadMeasuredFigures(a.measured);
  const double t_op = a.request.operating_time_h > 0 ? a.request.operating_time_h
                                                     : m.model.settings.operating_time_h;
  const double lead = a.request.lead_time_h > 0 ? a.request.lead_time_h
                                                : m.model.settings.required_lead_time_h;
  const CompiledModel measured = ApplyMeasured(m, figures, t_op, lead);
  const std::string table = RenderMeasuredComparison(
      CompareMeasured(m, measured, figures, a.request.sensors_as_tests, lead), figures);
  const ReportFormat format = Parsed<ReportFormat>(a.format);
  const std::string report = Render(measured, RunAnalyses(measured, a.request), format);
  if (format == ReportFormat::kTable) {
    Emit(a.output, table + report);
  } else {
    std::fputs(table.c_str(), stderr);
    Emit(a.output, report);
  }
  return 0;
}

int RunCheck(const std::string& path, bool quiet_warnings) {
  ModelCheck check = CheckModelFile(path);
  // The simulator links are checked against the simulator's own target list (libs/workflow).
  workflow::CheckSimulatorLinks(check.model.model, &check.problems);
  const Problems& problems = check.problems;
  for (const InputError& e : problems.errors) std::fprintf(stderr, "error: %s\n", e.what());
  if (!quiet_warnings) {
    for (const InputError& w : problems.warnings) std::fprintf(stderr, "warning: %s\n", w.what());
  }
  if (!problems.ok()) {
    std::fprintf(stderr, "%s: %zu error(s), %zu warning(s)\n", path.c_str(), problems.errors.size(),
                 problems.warnings.size());
    return 2;
  }
  const CompiledModel& m = check.model;
  std::printf(
      "%s: ok: %d blocks, %zu connections, %d failure modes, %d symptoms, %d effects, "
      "%d sensors, %d algorithms, %d maintenance tasks, %zu causal links; %zu warning(s)\n",
      path.c_str(), m.num_blocks(), m.model.connections.size(), m.num_modes, m.num_symptoms,
      m.num_effects, m.num_sensors, m.num_algorithms, m.num_tasks, m.causal_out.cols.size(),
      problems.warnings.size());
  return 0;
}

void RegisterAnalyze(CLI::App* design, int& exit_code) {
  auto aa = std::make_shared<AnalyzeArgs>();
  AnalysisRequest& q = aa->request;
  CLI::App* analyze = design->add_subcommand(
      "analyze", "Criticality, reliability, reachability, diagnosability, coverage, trade study");
  analyze->add_option("model", aa->model, "Design model YAML file")->required();
  std::vector<std::string> analyses = Names<Analysis>();
  analyses.emplace_back("all");
  analyze
      ->add_option("-a,--analysis", aa->analyses,
                   "Analyses to run (comma-separated or repeated): criticality, reliability, "
                   "reachability, diagnosability, coverage, trade, all")
      ->delimiter(',')
      ->check(CLI::IsMember(analyses));
  analyze->add_option("-f,--format", aa->format, "Output format")
      ->check(CLI::IsMember(Names<ReportFormat>()));
  analyze->add_option("-o,--output", aa->output, "Write to FILE (atomically) instead of stdout");
  analyze->add_option("-t,--target", q.targets,
                      "Reachability target id (block, failure mode, symptom, effect); "
                      "repeatable. Default: every high-risk failure mode");
  analyze
      ->add_option("--operating-time", q.operating_time_h,
                   "Operating time t [h] for Cm (overrides the model)")
      ->check(CLI::PositiveNumber);
  analyze->add_option("--horizon", q.horizon_h, "Reliability time horizon [h]")
      ->check(CLI::PositiveNumber);
  analyze->add_option("--steps", q.steps, "Reliability time-grid steps")
      ->check(CLI::Range(1, 10000));
  analyze->add_option("--lead-time", q.lead_time_h, "Required prognostic lead time [h]")
      ->check(CLI::PositiveNumber);
  analyze->add_option("--budget-cost", q.budget_cost, "Trade-study cost budget (0 = none)")
      ->check(CLI::NonNegativeNumber);
  analyze
      ->add_option("--budget-weight", q.budget_weight_kg,
                   "Trade-study weight budget [kg] (0 = none)")
      ->check(CLI::NonNegativeNumber);
  analyze->add_option("--method", aa->method, "Trade-study search: auto, greedy, exact")
      ->check(CLI::IsMember(Names<TradeMethod>()));
  analyze->add_flag("--plain-greedy", aa->plain_greedy,
                    "Re-evaluate every candidate at every greedy step (no lazy evaluation)");
  analyze->add_option("--measured", aa->measured,
                      "Campaign summary JSON (emaphm campaign summary --json) and/or prognostics "
                      "evaluation JSONs (emaphm prognose evaluate --scenario --json): measured "
                      "detection, false-alarm, timely-warning and lead-time figures replace the "
                      "declared ones (repeat the option for several files)");
  analyze
      ->add_option("--weight-false-alarm", q.weight_false_alarm,
                   "Trade-study penalty per expected false alarm (overrides the model)")
      ->check(CLI::NonNegativeNumber);
  analyze->add_flag("--no-sensor-tests", aa->no_sensor_tests,
                    "Only algorithms are tests (a sensor alone detects nothing)");
  analyze->callback([aa, &exit_code] { exit_code = RunAnalyze(*aa); });
}

void RegisterGraph(CLI::App* design, int& exit_code) {
  auto graph_model = std::make_shared<std::string>();
  auto graph_view = std::make_shared<std::string>("both");
  auto graph_out = std::make_shared<std::string>();
  CLI::App* graph = design->add_subcommand(
      "graph",
      "Write the functional model and failure propagation as Graphviz DOT, or as SVG "
      "(laid out in-process) when -o ends in .svg");
  graph->add_option("model", *graph_model, "Design model YAML file")->required();
  graph->add_option("--view", *graph_view, "functional, propagation or both")
      ->check(CLI::IsMember(Names<GraphView>()))
      ->capture_default_str();
  graph->add_option("-o,--output", *graph_out,
                    "Write to FILE (atomically) instead of stdout: .svg = SVG, else DOT");
  graph->callback([graph_model, graph_view, graph_out, &exit_code] {
    const CompiledModel m = LoadAndCompile(*graph_model);
    const std::string dot = ToDot(m, Parsed<GraphView>(*graph_view));
    const bool svg =
        graph_out->size() > 4 && graph_out->compare(graph_out->size() - 4, 4, ".svg") == 0;
    Emit(*graph_out, svg ? RenderDotToSvg(dot) : dot);
    exit_code = 0;
  });
}

void RegisterCheck(CLI::App* design, int& exit_code) {
  auto check_model = std::make_shared<std::string>();
  auto check_quiet = std::make_shared<bool>(false);
  CLI::App* check = design->add_subcommand(
      "check", "Validate a model: lists every problem found (file:line:column), exit 2 if any");
  check->add_option("model", *check_model, "Design model YAML file")->required();
  check->add_flag("--no-warnings", *check_quiet, "Do not print warnings");
  check->callback(
      [check_model, check_quiet, &exit_code] { exit_code = RunCheck(*check_model, *check_quiet); });
}

void RegisterSynth(CLI::App* design, int& exit_code) {
  struct SynthArgs {
    int32_t failure_modes = 10000, blocks = 0, sensors = -1, algorithms = -1;
    int64_t links = 0;
    uint64_t seed = 1;
    std::string output;
  };
  auto sa = std::make_shared<SynthArgs>();
  CLI::App* synth = design->add_subcommand(
      "synth", "Write a synthetic model of a given size (deterministic in --seed)");
  synth->add_option("--failure-modes", sa->failure_modes, "Number of failure modes")
      ->capture_default_str();
  synth->add_option("--blocks", sa->blocks, "Number of blocks (default: failure modes / 5)");
  synth->add_option("--sensors", sa->sensors, "Number of sensors (default: failure modes * 0.03)");
  synth->add_option("--algorithms", sa->algorithms,
                    "Number of algorithms (default: failure modes * 0.02)");
  synth->add_option("--links", sa->links, "Causal links (default: 5 per failure mode)");
  synth->add_option("--seed", sa->seed, "Random seed")->capture_default_str();
  synth->add_option("-o,--output", sa->output, "Write to FILE (atomically) instead of stdout");
  synth->callback([sa, &exit_code] {
    SynthOptions so = SynthOptions::Scaled(sa->failure_modes, sa->seed);
    if (sa->blocks > 0) so.blocks = sa->blocks;
    if (sa->sensors >= 0) so.sensors = sa->sensors;
    if (sa->algorithms >= 0) so.algorithms = sa->algorithms;
    if (sa->links > 0) so.causal_links = sa->links;
    std::string error;
    if (!so.IsValid(&error)) throw InputError(SourceMark{}, "--failure-modes", error);
    Emit(sa->output, ModelToYaml(SynthesizeModel(so)));
    exit_code = 0;
  });
}

}  // namespace

void RegisterDesign(CLI::App& app, int& exit_code) {
  CLI::App* design = app.add_subcommand(
      "design", "PHM design model (FMECA extended for PHM): analyses, graph, checks, synthesis");
  design->require_subcommand(1);
  RegisterAnalyze(design, exit_code);
  RegisterGraph(design, exit_code);
  RegisterCheck(design, exit_code);
  RegisterSynth(design, exit_code);
}

}  // namespace emaphm::cli
