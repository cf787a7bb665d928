// CLI conventions shared by every command: help, version, usage errors and exit codes.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "commands.h"

namespace emaphm::cli {
namespace {

int Run(std::vector<std::string> args) {
  args.insert(args.begin(), "emaphm");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  return RunCli(static_cast<int>(argv.size()), argv.data());
}

TEST(CliTest, HelpAndVersionExitZero) {
  testing::internal::CaptureStdout();
  EXPECT_EQ(Run({"--help"}), 0);
  const std::string help = testing::internal::GetCapturedStdout();
  for (const char* cmd : {"simulate", "targets", "design", "diagnose", "validate"}) {
    EXPECT_NE(help.find(cmd), std::string::npos) << cmd << " missing from --help";
  }
  testing::internal::CaptureStdout();
  EXPECT_EQ(Run({"--version"}), 0);
  EXPECT_NE(testing::internal::GetCapturedStdout().find("emaphm "), std::string::npos);
}

TEST(CliTest, UsageErrorsExitTwo) {
  testing::internal::CaptureStderr();
  EXPECT_EQ(Run({}), 2);                          // no subcommand
  EXPECT_EQ(Run({"frobnicate"}), 2);              // unknown subcommand
  EXPECT_EQ(Run({"simulate", "--no-such-flag"}), 2);
  EXPECT_EQ(Run({"simulate", "/nonexistent/scenario.yaml"}), 2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("/nonexistent/scenario.yaml"), std::string::npos) << err;
}

}  // namespace
}  // namespace emaphm::cli
