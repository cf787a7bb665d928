// `emaphm codegen monitor CONFIG -o DIR [--sample-rate HZ]`: the on-board monitor of a calibrated
// diagnosis config as C99 (libs/codegen, docs/codegen.md). Parses options, calls the library,
// prints.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "cli_util.h"
#include "commands.h"
#include "emaphm/codegen/monitor_codegen.h"

namespace emaphm::cli {

namespace {

struct CodegenArgs {
  std::string config, output;
  double sample_rate = 1000.0;
};

int RunCodegenMonitor(const CodegenArgs& a) {
  RequireFileKind(a.config, FileKind::kYaml, "a diagnosis config (YAML)");
  const diagnosis::OnboardModel model = codegen::LoadMonitorModel(a.config, a.sample_rate);
  const std::string provenance =
      "emaphm codegen monitor " + std::filesystem::path(a.config).filename().string() +
      " (calibration " +
      std::filesystem::path(diagnosis::LoadDiagnosisConfig(a.config).calibration_path)
          .filename()
          .string() +
      ")";
  codegen::WriteMonitorSources(codegen::GenerateMonitor(model, provenance), a.output);
  std::printf(
      "%s: monitor.h, monitor.c (%d-sample bins, a check every %d bins, %d checks per "
      "residual window, at %g Hz)\n",
      a.output.c_str(), model.bin_samples, model.step_bins, model.window_blocks, model.sample_rate);
  return 0;
}

}  // namespace

void RegisterCodegen(CLI::App& app, int& exit_code) {
  CLI::App* codegen =
      app.add_subcommand("codegen", "Generate embeddable code from a calibrated configuration");
  codegen->require_subcommand(1);
  auto a = std::make_shared<CodegenArgs>();
  CLI::App* monitor = codegen->add_subcommand(
      "monitor", "The on-board monitor (recursive estimator, detection, isolation) as C99");
  monitor->add_option("config", a->config, "Calibrated diagnosis config (YAML)")->required();
  monitor->add_option("-o,--output", a->output, "Output directory (monitor.h, monitor.c)")
      ->required();
  monitor->add_option("--sample-rate", a->sample_rate, "Nominal sample rate [Hz] (default 1000)")
      ->check(CLI::PositiveNumber);
  monitor->callback([a, &exit_code] { exit_code = RunCodegenMonitor(*a); });
}

}  // namespace emaphm::cli
