// emaphm campaign end to end: a campaign killed with SIGKILL mid-way and resumed gives the result
// tables of an uninterrupted one; a bad spec exits 2 and creates no store; --resume refuses a
// store of another spec (exit 2); the summary JSON has the documented keys; design check rejects
// an unknown simulator target; design analyze --measured prints the comparison.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "run_cli.h"
#include "emaphm/core/json.h"
#include "emaphm/workflow/campaign_store.h"

extern char** environ;

namespace emaphm::cli {
namespace {

namespace fs = std::filesystem;

const std::string kSrc = EMAPHM_SOURCE_DIR;

int RunArgs(const std::vector<std::string>& args) { return cli::RunCliArgs(args); }

std::string Spec(const std::string& extra = "") {
  return "name: cli\n"
         "model: " + kSrc + "/examples/models/ema-generic.yaml\n"
         "diagnosis: " + kSrc + "/examples/diagnosis/landing-gear.yaml\n"
         "scenario: " + kSrc + "/examples/diagnosis/scenarios/healthy.yaml\n"
         "failure_modes: [motor.winding_short, motor.bearing_wear, lvdt.bias]\n"
         "levels: 2\n"
         "onset: {time: 2.5}\n"
         "duration: 5\n"
         "seed: 5\n"
         "healthy: {runs: 1}\n"
         "diagnosis_outputs:\n"
         "  winding_short: {failure_modes: [motor.winding_short], algorithm: diag.winding_estimator,"
         " severity: {scale: -1, offset: 1}}\n"
         "  bearing_wear: {failure_modes: [motor.bearing_wear], algorithm: prog.friction_trend}\n"
         "  position_sensor: {failure_modes: [lvdt.bias]}\n" + extra;
}

std::string Tables(const std::string& store) {
  return workflow::ResultTablesText(workflow::CampaignStore::OpenReadOnly(store).ReadRuns());
}

class CampaignCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("emaphm_campaign_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    spec_ = (dir_ / "c.yaml").string();
    std::ofstream(spec_) << Spec();
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string P(const std::string& n) const { return (dir_ / n).string(); }
  fs::path dir_;
  std::string spec_;
};

TEST_F(CampaignCli, KilledCampaignResumesToTheUninterruptedTables) {
  ASSERT_EQ(RunArgs({"campaign", "run", spec_, "-o", P("ref.sqlite"), "--threads", "2"}), 0);
  const std::string ref = Tables(P("ref.sqlite"));

  const std::string exe = std::string(EMAPHM_BINARY_DIR) + "/apps/emaphm/emaphm";
  ASSERT_TRUE(fs::exists(exe)) << exe;
  const std::string store = P("killed.sqlite");
  std::vector<std::string> args = {exe, "campaign", "run", spec_, "-o", store, "--threads", "2"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, exe.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  std::size_t stored = 0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (stored < 2 && std::chrono::steady_clock::now() < give_up) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    try {
      stored = workflow::CampaignStore::OpenReadOnly(store).CompletedRuns().size();
    } catch (const std::exception&) {
      stored = 0;  // not created yet
    }
  }
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  const std::size_t after_kill = workflow::CampaignStore::OpenReadOnly(store).CompletedRuns().size();
  EXPECT_GE(after_kill, 2u);
  EXPECT_LT(after_kill, 7u) << "the campaign finished before it was killed";

  ASSERT_EQ(RunArgs({"campaign", "run", spec_, "-o", store, "--resume", "--threads", "1"}), 0);
  EXPECT_EQ(Tables(store), ref);

  ASSERT_EQ(RunArgs({"campaign", "summary", store, "--json", P("s.json")}), 0);
  const nlohmann::json j = ReadJsonFile(P("s.json"));
  EXPECT_EQ(j["kind"], "emaphm.campaign_summary");
  for (const char* k : {"runs", "detection_probability", "detection_interval",
                        "isolation_probability", "median_delay_s", "severity_rmse"}) {
    EXPECT_TRUE(j["failure_modes"]["motor.winding_short"].contains(k)) << k;
  }
  for (const char* k : {"runs", "hours", "false_alarms", "false_alarm_rate_per_h",
                        "false_alarm_rate_upper_95_per_h"}) {
    EXPECT_TRUE(j["healthy"].contains(k)) << k;
  }
  EXPECT_EQ(j["failure_modes"]["motor.winding_short"]["runs"], 2);
  EXPECT_EQ(RunArgs({"design", "analyze", kSrc + "/examples/models/ema-generic.yaml", "-a",
                     "diagnosability", "--measured", P("s.json"), "-o", P("a.txt")}),
            0);
  std::ifstream in(P("a.txt"));
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_NE(ss.str().find("declared against measured detection"), std::string::npos);
  EXPECT_NE(ss.str().find("motor.winding_short"), std::string::npos);
}

TEST_F(CampaignCli, BadInputExitsTwoWithoutAStore) {
  std::ofstream(P("bad.yaml")) << Spec("levls: 2\n");
  EXPECT_EQ(RunArgs({"campaign", "run", P("bad.yaml"), "-o", P("bad.sqlite")}), 2);
  EXPECT_FALSE(fs::exists(P("bad.sqlite")));
  // A store of this spec, then --resume with another spec.
  std::ofstream(P("other.yaml")) << Spec("replicates: 2\n");
  ASSERT_EQ(RunArgs({"campaign", "run", spec_, "-o", P("s.sqlite"), "--max-runs", "1"}), 0);
  EXPECT_EQ(RunArgs({"campaign", "run", P("other.yaml"), "-o", P("s.sqlite"), "--resume"}), 2);
  EXPECT_EQ(RunArgs({"campaign", "summary", P("nothing.sqlite")}), 2);
  // design check: an unknown simulator target is bad input.
  std::string model;
  {
    std::ifstream m(kSrc + "/examples/models/ema-generic.yaml");
    std::stringstream ss;
    ss << m.rdbuf();
    model = ss.str();
  }
  model.replace(model.find("test.screw.jam_force"), 20, "test.screw.jamforce");
  std::ofstream(P("m.yaml")) << model;
  fs::copy_file(kSrc + "/examples/models/ema-generic-phm.yaml", P("ema-generic-phm.yaml"));
  EXPECT_EQ(RunArgs({"design", "check", P("m.yaml")}), 2);
}

}  // namespace
}  // namespace emaphm::cli
