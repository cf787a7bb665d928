// `emaphm validate cranfield` end to end on a small subset of the shipped data (runs 1-3 of four
// files), determinism, and bad input (exit code 2, message naming file and row, no output).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "run_cli.h"

namespace {

namespace fs = std::filesystem;
const std::string kData = EMAPHM_SHARED_DIR "/data/cranfield-linear-actuator";
const std::string kModel = EMAPHM_SOURCE_DIR "/examples/models/ema-generic.yaml";

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Copies the header and the rows of runs <= max_run of `name` into `dir`.
void CopySubset(const std::string& name, const fs::path& dir, int max_run) {
  std::ifstream in(kData + "/" + name);
  std::ofstream out(dir / name);
  std::string line;
  std::getline(in, line);
  out << line << "\n";
  while (std::getline(in, line)) {
    // run is the 6th field
    std::size_t pos = 0;
    for (int f = 0; f < 5; ++f) pos = line.find(',', pos) + 1;
    if (std::stoi(line.substr(pos)) <= max_run) out << line << "\n";
  }
}

int RunEmaphm(const std::vector<std::string>& args) { return emaphm::cli::RunCliArgs(args); }

class ValidateCranfield : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One directory per test process: ctest runs the tests of this file in parallel.
    dir_ = fs::temp_directory_path() /
           ("emaphm_validate_cranfield_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "subset");
    for (const char* f : {"normal.csv", "lackLubrication1.csv", "backlash2.csv", "spalling8.csv"}) {
      CopySubset(f, dir_ / "subset", 3);
    }
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
};
fs::path ValidateCranfield::dir_;

TEST_F(ValidateCranfield, LeaveOneRunOutOnSubsetWritesSchemaAndIsDeterministic) {
  const std::string json1 = (dir_ / "a.json").string(), json2 = (dir_ / "b.json").string();
  testing::internal::CaptureStdout();
  ASSERT_EQ(
      RunEmaphm({"validate", "cranfield", "--train", (dir_ / "subset").string(), "--json", json1}),
      0);
  const std::string table = testing::internal::GetCapturedStdout();
  EXPECT_NE(table.find("baseline_Q"), std::string::npos);
  EXPECT_NE(table.find("rig_model"), std::string::npos);
  ASSERT_EQ(RunEmaphm({"validate", "cranfield", "--train", (dir_ / "subset").string(), "--json",
                       json2, "-q"}),
            0);
  EXPECT_EQ(ReadText(json1), ReadText(json2));
  const nlohmann::json j = nlohmann::json::parse(ReadText(json1));
  EXPECT_EQ(j["schema"], "emaphm.validation.rig/1");
  EXPECT_EQ(j["protocol"]["mode"], "leave-one-run-out");
  EXPECT_EQ(j["protocol"]["folds"], 3);
  EXPECT_EQ(j["protocol"]["test_cycles"], 4 * 45);
  ASSERT_EQ(j["detectors"].size(), 7u);
  for (const char* name : {"baseline_T2", "baseline_Q", "baseline_T2_Q", "rig_model",
                           "conditioned_pca", "fused", "fused_adaptive"}) {
    const auto& d = j["detectors"][name];
    ASSERT_TRUE(d.is_object()) << name;
    EXPECT_EQ(d["healthy_cycles"], 45) << name;
    // Thresholds target 10 % of healthy cycles: the false alarms among 45 held-out healthy
    // cycles are at most 11, binomial(45, 0.1)'s 99.9 % quantile (P(X >= 12) = 0.12 %); measured
    // 0-5. The reported fraction is the count over the healthy cycles.
    const int false_alarms = d["false_alarms"];
    EXPECT_LE(false_alarms, 11) << name;
    EXPECT_DOUBLE_EQ(d["false_alarm_rate"].get<double>(), false_alarms / 45.0) << name;
    const auto& counts = d["detection_counts"]["spalling8"];
    EXPECT_EQ(counts["cycles"], 45);
    // Confusion matrix rows sum to the detected cycles of each fault type.
    int detected = 0, in_matrix = 0;
    for (const char* c : {"lackLubrication1", "backlash2", "spalling8"})
      detected += d["detection_counts"][c]["detected"].get<int>();
    for (const auto& row : d["isolation_confusion"]["matrix"])
      for (int v : row) in_matrix += v;
    EXPECT_EQ(in_matrix, detected) << name;
  }
  // Lack of lubrication raises the drive current by ~0.1 A at +20/+40 kgf (15 sigma of the
  // run-to-run spread): the rig-model detector must find most of it even with 2 training runs.
  EXPECT_GT(j["detectors"]["rig_model"]["detection_rate"]["lackLubrication1"].get<double>(), 0.6);
}

TEST_F(ValidateCranfield, TrainTestModeUsesSeparateDirectories) {
  fs::create_directories(dir_ / "test");
  fs::copy_file(dir_ / "subset" / "normal.csv", dir_ / "test" / "normal.csv",
                fs::copy_options::overwrite_existing);
  const std::string json = (dir_ / "tt.json").string();
  ASSERT_EQ(RunEmaphm({"validate", "cranfield", "--train", (dir_ / "subset").string(), "--test",
                       (dir_ / "test").string(), "--json", json, "-q", "--far", "0.05"}),
            0);
  const nlohmann::json j = nlohmann::json::parse(ReadText(json));
  EXPECT_EQ(j["protocol"]["mode"], "train-test");
  EXPECT_EQ(j["protocol"]["false_alarm_target"], 0.05);
  EXPECT_EQ(j["detectors"]["fused"]["healthy_cycles"], 45);
}

// --train-runs / --test-runs: a forward-in-time split of the --train files (runs 1-2 -> 3).
TEST_F(ValidateCranfield, ForwardSplitByRuns) {
  const std::string json = (dir_ / "fwd.json").string();
  ASSERT_EQ(RunEmaphm({"validate", "cranfield", "--train", (dir_ / "subset").string(),
                       "--train-runs", "1-2", "--test-runs", "3", "--json", json, "-q", "--fmeca",
                       kModel}),
            0);
  const nlohmann::json j = nlohmann::json::parse(ReadText(json));
  // Knowledge fusion: priors from the bundled FMECA (rates 11.1, 5, 2 per 10^6 h).
  const auto& modes = j["knowledge_fusion"]["modes"];
  ASSERT_EQ(modes.size(), 3u);
  EXPECT_EQ(modes[2]["fmeca_mode"], "ballscrew.spalling");
  EXPECT_NEAR(modes[2]["prior"].get<double>(), 2.0 / (5.0 + 2.0 + 100.0 / 9.0), 1e-3);
  const auto& post = j["knowledge_fusion"]["monitors"]["fused"]["posterior"]["lubrication"];
  EXPECT_NEAR(post[0].get<double>() + post[1].get<double>() + post[2].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(j["protocol"]["mode"], "train-test");
  EXPECT_EQ(j["protocol"]["train_runs"], (std::vector<int>{1, 2}));
  EXPECT_EQ(j["protocol"]["test_runs"], (std::vector<int>{3}));
  EXPECT_EQ(j["detectors"]["fused"]["healthy_cycles"], 15);
  EXPECT_EQ(j["protocol"]["test_cycles"], 4 * 15);
  const std::string bad = (dir_ / "fwd-bad.json").string();
  testing::internal::CaptureStderr();
  EXPECT_EQ(RunEmaphm({"validate", "cranfield", "--train", (dir_ / "subset").string(),
                       "--train-runs", "1-2", "--test-runs", "2-3", "--json", bad}),
            2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("run 2 is in both"), std::string::npos);
  testing::internal::CaptureStderr();
  EXPECT_EQ(RunEmaphm({"validate", "cranfield", "--train", (dir_ / "subset").string(),
                       "--test-runs", "3-x", "--json", bad}),
            2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("option --test-runs"), std::string::npos);
  EXPECT_FALSE(fs::exists(bad));
}

// emaphm fusion posterior on a hand-made campaign summary over two of the bundled model's modes
// (ballscrew.track_wear 5, ballscrew.spalling 2 per 10^6 h): the output linked to both isolates
// neither, the MAP rule picks track_wear; a mode the model lacks is exit code 2.
TEST_F(ValidateCranfield, FusionPosteriorOnACampaignSummary) {
  const fs::path summary = dir_ / "summary.json", out = dir_ / "posterior.json";
  std::ofstream(summary) << R"({"kind": "emaphm.campaign_summary",
    "failure_modes": {"ballscrew.track_wear": {"output": "screw"},
                      "ballscrew.spalling": {"output": "screw"}},
    "confusion": {"rows": ["ballscrew.track_wear", "ballscrew.spalling"],
                  "columns": ["none", "screw"], "counts": [[1, 3], [1, 3]]}})";
  testing::internal::CaptureStdout();
  ASSERT_EQ(RunEmaphm({"fusion", "posterior", "--model", kModel, "--summary", summary.string(),
                       "--json", out.string()}),
            0);
  const std::string text = testing::internal::GetCapturedStdout();
  EXPECT_NE(text.find("MAP ballscrew.track_wear"), std::string::npos) << text;
  const nlohmann::json j = nlohmann::json::parse(ReadText(out));
  EXPECT_EQ(j["outputs"]["screw"]["map_mode"], "ballscrew.track_wear");
  EXPECT_TRUE(j["outputs"]["screw"]["linked_mode"].is_null());
  EXPECT_NEAR(j["outputs"]["screw"]["posterior"]["ballscrew.track_wear"].get<double>(), 5.0 / 7.0,
              1e-12);
  std::ofstream(summary) << R"({"kind": "emaphm.campaign_summary",
    "confusion": {"rows": ["no.such_mode"], "columns": ["none"], "counts": [[1]]}})";
  fs::remove(out);
  testing::internal::CaptureStderr();
  EXPECT_EQ(RunEmaphm({"fusion", "posterior", "--model", kModel, "--summary", summary.string(),
                       "--json", out.string()}),
            2);
  EXPECT_NE(testing::internal::GetCapturedStderr().find("no.such_mode"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(ValidateCranfield, BadInputExitsWithCode2AndNoOutput) {
  const std::string json = (dir_ / "bad.json").string();
  EXPECT_EQ(RunEmaphm({"validate", "cranfield", "--train", (dir_ / "does-not-exist").string()}), 2);
  // A malformed number.
  fs::create_directories(dir_ / "bad");
  {
    std::ofstream out(dir_ / "bad" / "normal.csv");
    out << ReadText(dir_ / "subset" / "normal.csv").substr(0, 200) << "x,y\n";
  }
  testing::internal::CaptureStderr();
  EXPECT_EQ(
      RunEmaphm({"validate", "cranfield", "--train", (dir_ / "bad").string(), "--json", json}), 2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("normal.csv:"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(json));
  EXPECT_EQ(
      RunEmaphm({"validate", "cranfield", "--train", (dir_ / "subset").string(), "--far", "0.7"}),
      2);
}

TEST_F(ValidateCranfield, CycleTooShortFailsUnlessSkipped) {
  // Drop the retraction of cycle 1 (rows 2..201 of 324 kept).
  fs::create_directories(dir_ / "short");
  for (const char* f : {"lackLubrication1.csv", "backlash2.csv"}) {
    fs::copy_file(dir_ / "subset" / f, dir_ / "short" / f, fs::copy_options::overwrite_existing);
  }
  {
    std::ifstream in(dir_ / "subset" / "normal.csv");
    std::ofstream out(dir_ / "short" / "normal.csv");
    std::string line;
    for (int k = 0; std::getline(in, line); ++k) {
      if (k >= 202 && k <= 324) continue;
      out << line << "\n";
    }
  }
  const std::string json = (dir_ / "short.json").string();
  testing::internal::CaptureStderr();
  EXPECT_EQ(
      RunEmaphm({"validate", "cranfield", "--train", (dir_ / "short").string(), "--json", json}),
      2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("normal.csv:2"), std::string::npos) << err;
  EXPECT_NE(err.find("too short to segment"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(json));
  testing::internal::CaptureStderr();
  EXPECT_EQ(RunEmaphm({"validate", "cranfield", "--train", (dir_ / "short").string(), "--json",
                       json, "-q", "--skip-bad-cycles"}),
            0);
  const std::string log = testing::internal::GetCapturedStderr();
  EXPECT_NE(log.find("skipped 1 unusable cycle"), std::string::npos) << log;
  const nlohmann::json j = nlohmann::json::parse(ReadText(json));
  EXPECT_EQ(j["protocol"]["skipped_cycles"], 1);
  EXPECT_EQ(j["detectors"]["rig_model"]["healthy_cycles"], 44);
}

}  // namespace
