// `emaphm design analyze|graph|check|synth`: PHM design model (FMECA extended for PHM).
// Parses options, calls libs/design, prints. Definitions: docs/design-model.md.
#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "commands.h"
#include "emaphm/core/atomic_file.h"
#include "emaphm/core/error.h"
#include "emaphm/design/analyses.h"
#include "emaphm/design/report.h"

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

struct AnalyzeArgs {
  std::string model;
  std::vector<std::string> analyses{"all"};
  std::string format = "table";
  std::string output;
  std::vector<std::string> targets;
  double operating_time_h = 0, horizon_h = 0, lead_time_h = 0;
  int steps = 0;
  double budget_cost = -1, budget_weight_kg = -1;
  std::string method = "auto";
  bool plain_greedy = false;
  bool no_sensor_tests = false;
};

void CheckOption(bool ok, const std::string& error, const char* option) {
  if (!ok) throw InputError(SourceMark{}, option, error);
}

int RunAnalyze(const AnalyzeArgs& a) {
  const CompiledModel m = LoadAndCompile(a.model);
  const ModelSettings& s = m.model.settings;
  auto wants = [&a](const char* name) {
    for (const std::string& x : a.analyses) {
      if (x == name || x == "all") return true;
    }
    return false;
  };
  std::string error;
  DesignReport report;
  CriticalityOptions copt = CriticalityOptions::FromModel(s);
  if (a.operating_time_h > 0) copt.operating_time_h = a.operating_time_h;
  CheckOption(copt.IsValid(&error), error, "analysis.criticality");
  const bool need_crit =
      wants("criticality") || wants("coverage") || (wants("reachability") && a.targets.empty());
  if (need_crit) report.criticality = AnalyzeCriticality(m, copt);
  if (wants("reliability")) {
    ModelSettings rs = s;
    if (a.horizon_h > 0) rs.reliability_horizon_h = a.horizon_h;
    if (a.steps > 0) rs.reliability_steps = a.steps;
    const ReliabilityOptions ropt = ReliabilityOptions::FromModel(rs);
    CheckOption(ropt.IsValid(&error), error, "--horizon");
    report.reliability = AnalyzeReliability(m, ropt);
  }
  if (wants("reachability")) {
    std::vector<std::string> targets = a.targets;
    if (targets.empty()) {
      for (int32_t i : report.criticality->high_risk) targets.push_back(m.node_id(i));
    }
    for (const std::string& t : targets) report.reachability.push_back(AnalyzeReachability(m, {t}));
  }
  if (wants("diagnosability")) {
    DiagnosabilityOptions dopt;
    dopt.sensors_as_tests = !a.no_sensor_tests;
    report.diagnosability = AnalyzeDiagnosability(m, dopt);
  }
  if (wants("coverage")) {
    CoverageOptions vopt = CoverageOptions::FromModel(s);
    if (a.lead_time_h > 0) vopt.required_lead_time_h = a.lead_time_h;
    CheckOption(vopt.IsValid(m, &error), error, "analysis.coverage");
    report.coverage = AnalyzeCoverage(m, *report.criticality, vopt);
  }
  if (wants("trade")) {
    TradeOptions topt = TradeOptions::FromModel(s);
    if (a.budget_cost >= 0) topt.budget_cost = a.budget_cost;
    if (a.budget_weight_kg >= 0) topt.budget_weight_kg = a.budget_weight_kg;
    if (a.lead_time_h > 0) topt.required_lead_time_h = a.lead_time_h;
    topt.method = a.method == "exact"    ? TradeMethod::kExact
                  : a.method == "greedy" ? TradeMethod::kGreedy
                                         : TradeMethod::kAuto;
    topt.lazy_greedy = !a.plain_greedy;
    topt.sensors_as_tests = !a.no_sensor_tests;
    CheckOption(topt.IsValid(&error), error, "--budget-cost");
    report.trade = AnalyzeTrade(m, topt);
  }
  // Only the analyses asked for are printed (criticality may have been computed as an input).
  if (!wants("criticality")) report.criticality.reset();
  std::string text;
  if (a.format == "json") {
    text = ToJson(m, report).dump(2) + "\n";
  } else if (a.format == "csv") {
    text = RenderCsv(m, report);
  } else {
    text = RenderTable(m, report);
  }
  Emit(a.output, text);
  return 0;
}

int RunCheck(const std::string& path, bool quiet_warnings) {
  Problems problems;
  Model model = LoadModelFile(path, &problems);
  CompiledModel m;
  if (problems.ok()) {
    m = Compile(std::move(model), &problems);
  } else {
    // Still resolve references so that dangling ids are reported in the same run.
    Problems more;
    m = Compile(std::move(model), &more);
    for (auto& e : more.errors) problems.errors.push_back(std::move(e));
    for (auto& w : more.warnings) problems.warnings.push_back(std::move(w));
  }
  // In file order: root file first, then by line and column.
  auto by_position = [&](const InputError& a, const InputError& b) {
    auto file_rank = [&](const std::string& f) {
      const auto& files = m.model.files;
      return std::find(files.begin(), files.end(), f) - files.begin();
    };
    return std::make_tuple(file_rank(a.mark().file), a.mark().line, a.mark().column) <
           std::make_tuple(file_rank(b.mark().file), b.mark().line, b.mark().column);
  };
  std::stable_sort(problems.errors.begin(), problems.errors.end(), by_position);
  std::stable_sort(problems.warnings.begin(), problems.warnings.end(), by_position);
  for (const InputError& e : problems.errors) std::fprintf(stderr, "error: %s\n", e.what());
  if (!quiet_warnings) {
    for (const InputError& w : problems.warnings) std::fprintf(stderr, "warning: %s\n", w.what());
  }
  if (!problems.ok()) {
    std::fprintf(stderr, "%s: %zu error(s), %zu warning(s)\n", path.c_str(), problems.errors.size(),
                 problems.warnings.size());
    return 2;
  }
  std::printf(
      "%s: ok: %d blocks, %zu connections, %d failure modes, %d symptoms, %d effects, "
      "%d sensors, %d algorithms, %d maintenance tasks, %zu causal links; %zu warning(s)\n",
      path.c_str(), m.num_blocks(), m.model.connections.size(), m.num_modes, m.num_symptoms,
      m.num_effects, m.num_sensors, m.num_algorithms, m.num_tasks, m.causal_out.cols.size(),
      problems.warnings.size());
  return 0;
}

}  // namespace

void RegisterDesign(CLI::App& app, int& exit_code) {
  CLI::App* design = app.add_subcommand(
      "design", "PHM design model (FMECA extended for PHM): analyses, graph, checks, synthesis");
  design->require_subcommand(1);

  // analyze
  auto aa = std::make_shared<AnalyzeArgs>();
  CLI::App* analyze = design->add_subcommand(
      "analyze", "Criticality, reliability, reachability, diagnosability, coverage, trade study");
  analyze->add_option("model", aa->model, "Design model YAML file")->required();
  analyze
      ->add_option("-a,--analysis", aa->analyses,
                   "Analyses to run (comma-separated or repeated): criticality, reliability, "
                   "reachability, diagnosability, coverage, trade, all")
      ->delimiter(',')
      ->check(CLI::IsMember({"criticality", "reliability", "reachability", "diagnosability",
                             "coverage", "trade", "all"}));
  analyze->add_option("-f,--format", aa->format, "Output format")
      ->check(CLI::IsMember({"table", "json", "csv"}));
  analyze->add_option("-o,--output", aa->output, "Write to FILE (atomically) instead of stdout");
  analyze->add_option("-t,--target", aa->targets,
                      "Reachability target id (block, failure mode, symptom, effect); "
                      "repeatable. Default: every high-risk failure mode");
  analyze
      ->add_option("--operating-time", aa->operating_time_h,
                   "Operating time t [h] for Cm (overrides the model)")
      ->check(CLI::PositiveNumber);
  analyze->add_option("--horizon", aa->horizon_h, "Reliability time horizon [h]")
      ->check(CLI::PositiveNumber);
  analyze->add_option("--steps", aa->steps, "Reliability time-grid steps")
      ->check(CLI::Range(1, 10000));
  analyze->add_option("--lead-time", aa->lead_time_h, "Required prognostic lead time [h]")
      ->check(CLI::PositiveNumber);
  analyze->add_option("--budget-cost", aa->budget_cost, "Trade-study cost budget (0 = none)")
      ->check(CLI::NonNegativeNumber);
  analyze
      ->add_option("--budget-weight", aa->budget_weight_kg,
                   "Trade-study weight budget [kg] (0 = none)")
      ->check(CLI::NonNegativeNumber);
  analyze->add_option("--method", aa->method, "Trade-study search: auto, greedy, exact")
      ->check(CLI::IsMember({"auto", "greedy", "exact"}));
  analyze->add_flag("--plain-greedy", aa->plain_greedy,
                    "Re-evaluate every candidate at every greedy step (no lazy evaluation)");
  analyze->add_flag("--no-sensor-tests", aa->no_sensor_tests,
                    "Only algorithms are tests (a sensor alone detects nothing)");
  analyze->callback([aa, &exit_code] { exit_code = RunAnalyze(*aa); });

  // graph
  auto graph_model = std::make_shared<std::string>();
  auto graph_view = std::make_shared<std::string>("both");
  auto graph_out = std::make_shared<std::string>();
  CLI::App* graph =
      design->add_subcommand("graph", "Write the functional model and failure propagation as DOT");
  graph->add_option("model", *graph_model, "Design model YAML file")->required();
  graph->add_option("--view", *graph_view, "functional, propagation or both")
      ->check(CLI::IsMember({"functional", "propagation", "both"}));
  graph->add_option("-o,--output", *graph_out, "Write to FILE (atomically) instead of stdout");
  graph->callback([graph_model, graph_view, graph_out, &exit_code] {
    const CompiledModel m = LoadAndCompile(*graph_model);
    const GraphView view = *graph_view == "functional"    ? GraphView::kFunctional
                           : *graph_view == "propagation" ? GraphView::kPropagation
                                                          : GraphView::kBoth;
    Emit(*graph_out, ToDot(m, view));
    exit_code = 0;
  });

  // check
  auto check_model = std::make_shared<std::string>();
  auto check_quiet = std::make_shared<bool>(false);
  CLI::App* check = design->add_subcommand(
      "check", "Validate a model: lists every problem found (file:line:column), exit 2 if any");
  check->add_option("model", *check_model, "Design model YAML file")->required();
  check->add_flag("--no-warnings", *check_quiet, "Do not print warnings");
  check->callback(
      [check_model, check_quiet, &exit_code] { exit_code = RunCheck(*check_model, *check_quiet); });

  // synth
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
    SynthOptions so;
    so.failure_modes = sa->failure_modes;
    so.blocks = sa->blocks > 0 ? sa->blocks : std::max(2, sa->failure_modes / 5);
    so.sensors = sa->sensors >= 0 ? sa->sensors : std::max(1, sa->failure_modes * 3 / 100);
    so.algorithms = sa->algorithms >= 0 ? sa->algorithms : std::max(1, sa->failure_modes * 2 / 100);
    so.causal_links = sa->links > 0 ? sa->links : int64_t{5} * sa->failure_modes;
    so.seed = sa->seed;
    std::string error;
    if (!so.IsValid(&error)) throw InputError(SourceMark{}, "--failure-modes", error);
    Emit(sa->output, ModelToYaml(SynthesizeModel(so)));
    exit_code = 0;
  });
}

}  // namespace emaphm::cli
