#pragma once
// The emaphm subcommands. Each Register* function adds one subcommand (or a group) to the CLI
// app; its callback parses options into a plain struct, calls a library, prints, and stores the
// process exit code in `exit_code` (0 ok, 1 runtime failure, 2 bad input). Bad input is thrown
// as emaphm::InputError and mapped to exit code 2 by main().

#include <CLI/CLI.hpp>

#include "run_cli.h"

namespace emaphm::cli {

void RegisterSimulate(CLI::App& app, int& exit_code);  // simulate, targets   (simulate_cmd.cc)
void RegisterDesign(CLI::App& app, int& exit_code);    // design ...          (design_cmd.cc)
void RegisterDiagnose(CLI::App& app, int& exit_code);  // diagnose ...        (diagnose_cmd.cc)
void RegisterValidate(CLI::App& app, int& exit_code);  // validate ...        (validate_cmd.cc)
void RegisterReport(CLI::App& app, int& exit_code);    // report              (report_cmd.cc)
void RegisterPrognose(CLI::App& app, int& exit_code);  // prognose ...        (prognose_cmd.cc)
void RegisterCampaign(CLI::App& app, int& exit_code);  // campaign run|summary (campaign_cmd.cc)
void RegisterInspect(CLI::App& app, int& exit_code);   // inspect, convert    (inspect_cmd.cc)
void RegisterCodegen(CLI::App& app, int& exit_code);   // codegen monitor     (codegen_cmd.cc)
void RegisterTwin(CLI::App& app, int& exit_code);      // twin tune|check     (twin_cmd.cc)
void RegisterFusion(CLI::App& app, int& exit_code);    // fusion posterior    (fusion_cmd.cc)

}  // namespace emaphm::cli
