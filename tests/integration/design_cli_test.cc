// emaphm design end to end: exit codes, atomic JSON output, synth determinism.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_cli.h"

namespace emaphm::cli {
namespace {

namespace fs = std::filesystem;

int RunArgs(const std::vector<std::string>& args) { return cli::RunCliArgs(args); }

std::string Slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class DesignCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("emaphm_design_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
  const std::string model_ = std::string(EMAPHM_SOURCE_DIR) + "/examples/models/ema-generic.yaml";
};

TEST_F(DesignCli, BundledModelChecksAndAnalysesToJson) {
  testing::internal::CaptureStdout();
  EXPECT_EQ(RunArgs({"design", "check", model_}), 0);
  const fs::path out = dir_ / "design.json";
  EXPECT_EQ(RunArgs({"design", "analyze", model_, "-a", "criticality", "-f", "json", "-o",
                     out.string()}),
            0);
  testing::internal::GetCapturedStdout();
  const auto j = nlohmann::json::parse(Slurp(out));
  EXPECT_EQ(j.at("schema"), "emaphm.design.analysis/1");
  EXPECT_EQ(j.at("model").at("counts").at("failure_modes"), 36);
}

TEST_F(DesignCli, BadModelExitsTwoWithPositionAndWritesNothing) {
  const fs::path bad = dir_ / "bad.yaml";
  std::ofstream(bad) << "name: x\nblocks:\n  - id: motor\n    colour: red\n";
  const fs::path out = dir_ / "out.json";
  testing::internal::CaptureStderr();
  testing::internal::CaptureStdout();
  EXPECT_EQ(RunArgs({"design", "check", bad.string()}), 2);
  EXPECT_EQ(RunArgs({"design", "analyze", bad.string(), "-f", "json", "-o", out.string()}), 2);
  const std::string err = testing::internal::GetCapturedStderr() + testing::internal::GetCapturedStdout();
  EXPECT_NE(err.find(bad.string() + ":4:"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(DesignCli, SynthIsDeterministicInSeed) {
  const fs::path a = dir_ / "a.yaml", b = dir_ / "b.yaml", c = dir_ / "c.yaml";
  testing::internal::CaptureStdout();
  ASSERT_EQ(RunArgs({"design", "synth", "--failure-modes", "200", "--seed", "3", "-o", a.string()}), 0);
  ASSERT_EQ(RunArgs({"design", "synth", "--failure-modes", "200", "--seed", "3", "-o", b.string()}), 0);
  ASSERT_EQ(RunArgs({"design", "synth", "--failure-modes", "200", "--seed", "4", "-o", c.string()}), 0);
  EXPECT_EQ(RunArgs({"design", "check", a.string(), "--no-warnings"}), 0);
  testing::internal::GetCapturedStdout();
  EXPECT_EQ(Slurp(a), Slurp(b));
  EXPECT_NE(Slurp(a), Slurp(c));
}

}  // namespace
}  // namespace emaphm::cli
