// emaphm twin tune | check | figures: the digital twin of the Cranfield rig tuned to healthy recorded
// cycles and checked on other runs (docs/twin.md).
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.h"
#include "emaphm/core/atomic_file.h"
#include "emaphm/core/error.h"
#include "emaphm/core/json.h"
#include "emaphm/io/cranfield_import.h"
#include "emaphm/twin/drift.h"
#include "emaphm/twin/faults.h"
#include "emaphm/twin/figures.h"
#include "emaphm/twin/figures_json.h"
#include "emaphm/twin/rig_params.h"
#include "emaphm/twin/rig_sim.h"
#include "emaphm/twin/tuning.h"

namespace emaphm::cli {
namespace {

struct TwinArgs {
  std::string rig_path;
  std::string data_dir;
  std::string output;
  std::string json_path;
  std::vector<int> runs{1, 2, 3, 4};
  std::vector<int> check_runs{5, 6, 7};
  int iterations = 25;
  std::vector<std::string> parameters;  // empty: every tunable parameter
};

std::vector<validation::RigCycle> LoadHealthy(const std::string& dir) {
  const io::RecordedCyclesFile file = io::ReadCranfieldFile(dir + "/normal.csv");
  std::vector<validation::RigCycle> cycles;
  for (const TimeSeries& ts : file.cycles) cycles.push_back(validation::RigCycleFromTimeSeries(ts));
  return cycles;
}

nlohmann::json CheckJson(const std::vector<twin::MovementCheck>& checks) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& m : checks) {
    auto errors = [](const twin::TraceErrors& e) {
      return nlohmann::json{{"twin_rms", JsonNumber(e.twin)}, {"scatter_rms", JsonNumber(e.scatter)},
                            {"ratio", JsonNumber(e.ratio())}};
    };
    out.push_back({{"load_N", JsonNumber(m.load)}, {"movement", m.movement}, {"cycles", m.cycles},
                   {"position_error_m", errors(m.position_error)}, {"current_A", errors(m.current)}});
  }
  return out;
}

std::string FormatCheck(const std::vector<twin::MovementCheck>& checks) {
  std::string out = fmt::format("{:>9} {:<11} {:>6} | {:>9} {:>9} {:>6} | {:>8} {:>8} {:>6}\n",
                                "load kgf", "movement", "cycles", "e twin mm", "e scat mm", "ratio",
                                "i twin A", "i scat A", "ratio");
  double worst = 0.0;
  for (const auto& m : checks) {
    out += fmt::format("{:>9.0f} {:<11} {:>6} | {:>9.3f} {:>9.3f} {:>6.2f} | {:>8.4f} {:>8.4f} {:>6.2f}\n",
                       m.load / 9.80665, m.movement, m.cycles, m.position_error.twin * 1e3,
                       m.position_error.scatter * 1e3, m.position_error.ratio(), m.current.twin,
                       m.current.scatter, m.current.ratio());
    worst = std::max({worst, m.position_error.ratio(), m.current.ratio()});
  }
  return out + fmt::format("largest ratio twin / scatter: {:.2f} (target <= 2)\n", worst);
}

int RunTune(const TwinArgs& a, bool tune) {
  twin::RigParams rig = twin::LoadRigParams(a.rig_path);
  const auto cycles = LoadHealthy(a.data_dir);
  nlohmann::json j{{"schema", "emaphm.twin.tuning/1"}, {"rig", a.rig_path}, {"data", a.data_dir},
                   {"train_runs", a.runs}, {"check_runs", a.check_runs}};
  if (tune) {
    twin::TuningOptions options;
    options.runs = a.runs;
    options.max_iterations = a.iterations;
    options.parameters = a.parameters;
    std::string why;
    if (!options.IsValid(&why)) throw InputError("invalid option: " + why);
    const twin::TuningSummary s = twin::TuneRig(rig, cycles, options);
    rig = s.params;
    std::string header = fmt::format(
        "Tuned by: emaphm twin tune {} --data {}{} (runs {}), {} iterations, cost {:.6g} -> {:.6g}\n"
        "Tuned parameters (start -> value):", a.rig_path, a.data_dir,
        a.parameters.empty() ? std::string() : fmt::format(" --parameters {}", fmt::join(a.parameters, ",")),
        fmt::join(a.runs, ","), s.iterations, s.initial_cost, s.final_cost);
    std::printf("%s\n", s.report.c_str());
    nlohmann::json params = nlohmann::json::object();
    for (const auto& p : s.parameters) {
      header += fmt::format("\n  {} {:.6g} -> {:.6g}", p.name, p.initial, p.value);
      std::printf("  %-28s %12.6g -> %12.6g   [%g, %g]\n", p.name.c_str(), p.initial, p.value,
                  p.lower, p.upper);
      params[p.name] = {{"initial", JsonNumber(p.initial)}, {"value", JsonNumber(p.value)}};
    }
    j["parameters"] = params;
    j["initial_cost"] = JsonNumber(s.initial_cost);
    j["final_cost"] = JsonNumber(s.final_cost);
    j["iterations"] = s.iterations;
    if (!s.usable) throw std::runtime_error("tuning failed: " + s.report);
    if (!a.output.empty()) WriteFileAtomically(a.output, twin::FormatRigParams(rig, header));
  }
  const auto checks = twin::CheckTwin(rig, cycles, a.runs, a.check_runs);
  std::printf("Check on healthy runs %s against the run-to-run scatter (about the mean of runs %s):\n%s",
              fmt::format("{}", fmt::join(a.check_runs, ",")).c_str(),
              fmt::format("{}", fmt::join(a.runs, ",")).c_str(), FormatCheck(checks).c_str());
  j["check"] = CheckJson(checks);
  const auto drift = twin::EstimateRunDrift(cycles, a.runs, a.check_runs);
  std::printf("\nRun-to-run drift of the healthy steady current (trend over runs %s; RMS of the test "
              "runs' means about the training mean and about the trend):\n%s",
              fmt::format("{}", fmt::join(a.runs, ",")).c_str(), twin::FormatRunDrift(drift).c_str());
  for (const auto& d : drift) {
    j["drift"].push_back({{"load_n", JsonNumber(d.load)}, {"feature", d.feature}, {"runs", d.runs},
                          {"run_means", d.run_means}, {"slope_per_run", JsonNumber(d.trend.slope)},
                          {"slope_se", JsonNumber(d.trend.slope_se)},
                          {"test_rms_about_mean", JsonNumber(d.test_rms_about_mean)},
                          {"test_rms_about_trend", JsonNumber(d.test_rms_about_trend)}});
  }
  if (!a.json_path.empty()) WriteJsonAtomically(a.json_path, j);
  return 0;
}

struct FigureArgs {
  std::string rig_path, data_dir, output_dir, json_path;
  double load_kgf = 20.0;
  std::vector<std::string> conditions{"normal", "lackLubrication2", "backlash2", "spalling8"};
};

int RunFigures(const FigureArgs& a) {
  if (a.output_dir.empty() && a.json_path.empty()) {
    throw InputError("twin figures: give -o DIR (SVG files), --json FILE (overlay data) or both");
  }
  const twin::RigParams rig = twin::LoadRigParams(a.rig_path);
  const double load = a.load_kgf * 9.80665;
  // Every condition is read and simulated before anything is written (no partial output).
  std::vector<std::vector<validation::RigCycle>> recorded;
  std::vector<validation::RigCycle> simulated;
  for (const auto& condition : a.conditions) {
    const io::RecordedCyclesFile file = io::ReadCranfieldFile(a.data_dir + "/" + condition + ".csv");
    std::vector<validation::RigCycle> cycles;
    for (const TimeSeries& ts : file.cycles) {
      validation::RigCycle c = validation::RigCycleFromTimeSeries(ts);
      if (std::fabs(c.load - load) <= 0.005 * std::fabs(load)) cycles.push_back(std::move(c));
    }
    if (cycles.empty()) {
      throw InputError(fmt::format("{}: no cycle at {:g} kgf", file.path, a.load_kgf));
    }
    twin::CheckCyclesFitRig(rig, cycles);
    simulated.push_back(twin::SimulateRigCycle(twin::ApplyRigFault(rig, condition),
                                               {.load = load, .noise = false, .condition = condition})
                            .cycle);
    recorded.push_back(std::move(cycles));
  }
  std::vector<twin::OverlayTraces> traces;
  for (std::size_t k = 0; k < a.conditions.size(); ++k) {
    twin::OverlayTraces t{fmt::format("{} at {:g} kgf: {} recorded cycles and the twin",
                                      a.conditions[k], a.load_kgf, recorded[k].size()),
                          a.conditions[k], {}, &simulated[k]};
    for (const auto& c : recorded[k]) t.recorded.push_back(&c);
    traces.push_back(std::move(t));
  }
  if (!a.output_dir.empty()) {
    std::filesystem::create_directories(a.output_dir);
    for (const auto& t : traces) {
      const std::string path =
          fmt::format("{}/twin-{}-{:g}kgf.svg", a.output_dir, t.condition, a.load_kgf);
      WriteFileAtomically(path, twin::OverlaySvg(t));
      std::printf("wrote %s\n", path.c_str());
    }
  }
  if (!a.json_path.empty()) {
    WriteJsonAtomically(a.json_path, twin::OverlayJson(traces, {a.rig_path, a.data_dir, load}), -1);
    std::printf("wrote %s\n", a.json_path.c_str());
  }
  return 0;
}

void AddCommon(CLI::App* cmd, TwinArgs* a) {
  cmd->add_option("rig", a->rig_path, "rig configuration YAML (examples/twin/cranfield-rig.yaml)")
      ->required();
  cmd->add_option("--data", a->data_dir, "directory holding normal.csv (Cranfield layout)")->required();
  cmd->add_option("--runs", a->runs, "training runs (default 1 2 3 4)")->delimiter(',');
  cmd->add_option("--check-runs", a->check_runs, "runs to check on (default 5 6 7)")->delimiter(',');
  cmd->add_option("--json", a->json_path, "write parameters and check as JSON");
}

}  // namespace

void RegisterTwin(CLI::App& app, int& exit_code) {
  CLI::App* group = app.add_subcommand("twin", "Digital twin of the Cranfield rig (docs/twin.md)");
  group->require_subcommand(1);
  auto tune = std::make_shared<TwinArgs>();
  CLI::App* t = group->add_subcommand(
      "tune", "Identify the twin's parameters from healthy runs (Ceres) and check it on others");
  AddCommon(t, tune.get());
  t->add_option("-o,--output", tune->output, "write the tuned rig configuration YAML");
  t->add_option("--iterations", tune->iterations, "maximum solver iterations (default 25)");
  t->add_option("--parameters", tune->parameters,
                "tune only these dotted parameters (default: all tunable ones)")->delimiter(',');
  t->callback([tune, &exit_code] { exit_code = RunTune(*tune, true); });
  auto check = std::make_shared<TwinArgs>();
  CLI::App* c = group->add_subcommand(
      "check", "RMS errors of the twin against healthy runs, next to the run-to-run scatter");
  AddCommon(c, check.get());
  c->callback([check, &exit_code] { exit_code = RunTune(*check, false); });
  auto fig = std::make_shared<FigureArgs>();
  CLI::App* f = group->add_subcommand(
      "figures",
      "Overlays of recorded cycles and the twin (healthy and one stage of each fault): SVG files "
      "and/or their data as JSON for emaphm report");
  f->add_option("rig", fig->rig_path, "tuned rig configuration YAML")->required();
  f->add_option("--data", fig->data_dir, "directory of the Cranfield CSV files")->required();
  f->add_option("-o,--output-dir", fig->output_dir, "directory for the SVG files");
  f->add_option("--json", fig->json_path,
                "write the traces as JSON (emaphm.twin.overlay/1, for emaphm report)");
  f->add_option("--load", fig->load_kgf, "load level [kgf] (default 20)");
  f->add_option("--conditions", fig->conditions, "conditions to draw")->delimiter(',');
  f->callback([fig, &exit_code] { exit_code = RunFigures(*fig); });
}

}  // namespace emaphm::cli
