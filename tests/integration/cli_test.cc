// CLI conventions shared by every command: help, version, usage errors and exit codes.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "run_cli.h"

namespace emaphm::cli {
namespace {

int RunArgs(const std::vector<std::string>& args) { return RunCliArgs(args); }

TEST(CliTest, HelpAndVersionExitZero) {
  testing::internal::CaptureStdout();
  EXPECT_EQ(RunArgs({"--help"}), 0);
  const std::string help = testing::internal::GetCapturedStdout();
  for (const char* cmd : {"simulate", "targets", "design", "diagnose", "validate"}) {
    EXPECT_NE(help.find(cmd), std::string::npos) << cmd << " missing from --help";
  }
  testing::internal::CaptureStdout();
  EXPECT_EQ(RunArgs({"--version"}), 0);
  EXPECT_NE(testing::internal::GetCapturedStdout().find("emaphm "), std::string::npos);
}

TEST(CliTest, UsageErrorsExitTwo) {
  testing::internal::CaptureStderr();
  EXPECT_EQ(RunArgs({}), 2);                          // no subcommand
  EXPECT_EQ(RunArgs({"frobnicate"}), 2);              // unknown subcommand
  EXPECT_EQ(RunArgs({"simulate", "--no-such-flag"}), 2);
  EXPECT_EQ(RunArgs({"simulate", "/nonexistent/scenario.yaml"}), 2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("/nonexistent/scenario.yaml"), std::string::npos) << err;
}

}  // namespace
}  // namespace emaphm::cli
