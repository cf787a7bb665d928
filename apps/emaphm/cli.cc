#include <fmt/format.h>

#include <cstdio>
#include <exception>

#include "cli_util.h"
#include "commands.h"
#include "emaphm/core/error.h"

#ifndef EMAPHM_VERSION
#define EMAPHM_VERSION "unknown"
#endif

namespace emaphm::cli {

int RunCli(int argc, const char* const* argv) {
  CLI::App app{"emaphm: workbench for electro-mechanical actuator diagnostics and prognostics"};
  app.set_version_flag("--version", std::string("emaphm ") + EMAPHM_VERSION);
  app.require_subcommand(1);
  int exit_code = 0;
  RegisterSimulate(app, exit_code);
  RegisterDesign(app, exit_code);
  RegisterDiagnose(app, exit_code);
  RegisterValidate(app, exit_code);
  RegisterReport(app, exit_code);
  RegisterPrognose(app, exit_code);
  RegisterCampaign(app, exit_code);
  RegisterInspect(app, exit_code);
  RegisterCodegen(app, exit_code);
  RegisterTwin(app, exit_code);
  RegisterFusion(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11 returns 0 for --help/--version; usage errors become exit code 2, named precisely
    // where CLI11's own message would not (unknown or missing commands and options).
    if (e.get_exit_code() != 0) {
      if (const auto what = DescribeUsageError(app, argc, argv)) {
        std::fprintf(stderr, "emaphm: error: %s\n", what->c_str());
        return 2;
      }
    }
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const InputError& e) {
    std::fprintf(stderr, "emaphm: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "emaphm: error: %s\n", e.what());
    return 1;
  }
  return exit_code;
}

int RunCliArgs(const std::vector<std::string>& args) {
  std::vector<const char*> argv{"emaphm"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  return RunCli(static_cast<int>(argv.size()), argv.data());
}

}  // namespace emaphm::cli
