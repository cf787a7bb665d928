// `emaphm simulate SCENARIO -o run.h5|run.csv` and `emaphm targets [SCENARIO]`.
#include <fmt/format.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "cli_util.h"
#include "commands.h"
#include "emaphm/core/atomic_file.h"
#include "emaphm/core/error.h"
#include "emaphm/ema/run.h"
#include "emaphm/ema/scenario.h"
#include "emaphm/ema/scenario_overrides.h"
#include "emaphm/io/csv.h"
#include "emaphm/io/hdf5.h"
#include "stream_output.h"

namespace emaphm::cli {

namespace {

struct SimulateOptions {
  std::string scenario;
  std::string output;
  std::string format;  // "", "hdf5", "csv"
  std::vector<std::string> sets;
  std::vector<std::string> channels;
  std::string summary_json;
  bool quiet = false;
};

std::string ResolveFormat(const SimulateOptions& o) {
  if (!o.format.empty()) {
    if (o.format == "hdf5" || o.format == "h5") return "hdf5";
    if (o.format == "csv") return "csv";
    throw InputError(fmt::format("--format: unknown format '{}' (expected h5 or csv)", o.format));
  }
  const auto dot = o.output.rfind('.');
  const std::string ext = dot == std::string::npos ? "" : o.output.substr(dot + 1);
  if (ext == "h5" || ext == "hdf5") return "hdf5";
  if (ext == "csv") return "csv";
  throw InputError(fmt::format(
      "-o {}: cannot infer the format from the extension (use .h5 or .csv, or --format)",
      o.output));
}

// The output directory must exist and be writable, checked before simulating.
void CheckWritable(const std::string& path, const char* option) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    throw InputError(fmt::format("{} {}: directory '{}' does not exist", option, path, dir.string()));
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw InputError(fmt::format("{} {}: directory '{}' is not writable", option, path, dir.string()));
  }
}

int RunSimulate(const SimulateOptions& o) {
  const std::string format = o.output.empty() ? "" : ResolveFormat(o);
  if (!o.output.empty()) CheckWritable(o.output, "-o");
  if (!o.summary_json.empty()) CheckWritable(o.summary_json, "--summary-json");
  RequireFileKind(o.scenario, FileKind::kYaml, "a scenario (YAML)");
  ema::CheckSetArguments(o.sets);
  ema::Scenario scenario;
  ema::AttributeSetErrors(o.sets, [&] { scenario = ema::LoadScenarioFile(o.scenario, o.sets); });
  if (!o.channels.empty()) scenario.channel_patterns = o.channels;
  Progress progress("simulate " + scenario.name);
  // Stream the rows to the output file as they are produced (memory independent of the
  // duration); the file appears only if the run finishes.
  std::unique_ptr<StreamingOutput> stream;
  ema::RunOptions run_options;
  if (!o.output.empty()) {
    const auto expected =
        static_cast<std::size_t>(scenario.sim.duration / scenario.sim.log_period + 1.5);
    stream = std::make_unique<StreamingOutput>(o.output, format, scenario.channel_patterns,
                                               ema::ScenarioMetadata(scenario), expected);
    run_options.keep_series = false;
    run_options.observer = stream.get();
  } else {
    run_options.keep_series = false;  // summary only
  }
  ema::RunResult result =
      ema::RunScenario(scenario, [&](double f) { progress.Update(f); }, run_options);
  progress.Finish();
  const bool ok = result.summary.sim.ok();
  if (!ok) {
    std::fprintf(stderr, "emaphm: error: simulation stopped: %s\n",
                 result.summary.sim.message.c_str());
  } else if (stream) {
    stream->Commit();
  }
  if (!o.summary_json.empty()) WriteFileAtomically(o.summary_json, result.summary.ToJson());
  if (!o.quiet) {
    std::printf("scenario %s: %s, %s fidelity, %g s\n", scenario.name.c_str(),
                EnumName(scenario.bed.configuration), EnumName(scenario.bed.fidelity),
                scenario.sim.duration);
    std::printf("%s", result.summary.Report().c_str());
    if (ok && !o.output.empty()) {
      std::error_code ec;
      const auto bytes = std::filesystem::file_size(o.output, ec);
      std::printf("wrote %zu channels x %zu samples (%s) to %s\n", stream->channels(),
                  stream->rows(), ec ? "size unknown" : FormatBytes(bytes).c_str(),
                  o.output.c_str());
    }
  }
  return ok ? 0 : 1;
}

int RunTargets(const std::string& scenario_path) {
  ema::BedConfiguration configuration = ema::BedConfiguration::kTestBed;
  ema::BedParams params;
  if (!scenario_path.empty()) {
    RequireFileKind(scenario_path, FileKind::kYaml, "a scenario (YAML)");
    const auto s = ema::LoadScenarioFile(scenario_path);
    configuration = s.bed.configuration;
    params = s.params;
  }
  std::printf("# signals (fault kinds: gain, bias, noise, stuck, drift)\n");
  for (const auto& s : ema::TestBed::Signals(configuration)) {
    std::printf("signal     %-40s [%s]  %s\n", s.name.c_str(), s.unit.c_str(),
                s.description.c_str());
  }
  std::printf("# parameters (fault kinds: gain, offset); value, valid range\n");
  const auto& table = ema::BedParameterTable();
  const bool two = configuration == ema::BedConfiguration::kTestBed;
  for (int i = 0; i < table.size(); ++i) {
    const auto& info = table.info(i);
    if (!two && info.name.rfind("load.", 0) == 0) continue;
    std::printf("parameter  %-40s [%s]  %.6g in %s  %s\n", info.name.c_str(), info.unit.c_str(),
                table.Get(params, i), info.RangeText().c_str(), info.description.c_str());
  }
  std::printf("# fault presets\n");
  for (const auto& p : ema::FaultPresets()) {
    std::printf("preset     %-18s %s  (%s)\n", p.name.c_str(), p.description.c_str(),
                p.keys.c_str());
  }
  return 0;
}

}  // namespace

void RegisterSimulate(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<SimulateOptions>();
  CLI::App* sim = app.add_subcommand("simulate", "Simulate a test-bed scenario (YAML)");
  sim->add_option("scenario", opts->scenario, "Scenario file (YAML)")->required();
  sim->add_option("-o,--output", opts->output, "Output file (.h5 or .csv)");
  sim->add_option("--format", opts->format,
                  "Output format: h5 or csv (hdf5 = h5; default: from the -o extension)");
  sim->add_option("--set", opts->sets, "Override a scenario value: key=value (repeatable)");
  sim->add_option("--channels", opts->channels,
                  "Channel glob patterns to write (default: the scenario's logging.channels)")
      ->delimiter(',');
  sim->add_option("--summary-json", opts->summary_json, "Write the run summary as JSON");
  sim->add_flag("-q,--quiet", opts->quiet, "Print nothing on success");
  sim->callback([opts, &exit_code]() { exit_code = RunSimulate(*opts); });

  auto path = std::make_shared<std::string>();
  CLI::App* targets = app.add_subcommand(
      "targets", "List every signal and parameter faults can target, with units");
  targets->add_option("scenario", *path, "Scenario (selects the configuration and values)");
  targets->callback([path, &exit_code]() { exit_code = RunTargets(*path); });
}

}  // namespace emaphm::cli
