// `emaphm prognose evaluate CONFIG --scenario RTF.yaml` end to end on simulated run-to-failure
// trajectories: the truth end of life, the JSON contract, determinism across thread counts, and
// bad input (exit 2, a location, no partial output). A fast-wearing bearing keeps it short: with
// k = 2e-5 (8x the bundled example) the median unit reaches 10 % extra friction after about
// 86,400 s / 8 = 10,800 s of cycling, i.e. 18 simulated cycles and 6 health checks.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_harness.h"
#include "emaphm/core/json.h"
#include "emaphm/prognostics/config.h"
#include "emaphm/workflow/run_to_failure.h"
#include "sanitizers.h"

namespace emaphm {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kExamples = std::string(EMAPHM_SOURCE_DIR) + "/examples";

using test::CliResult;

CliResult Cli(const std::vector<std::string>& args) { return test::RunCliCaptured(args); }

std::string ReadText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

constexpr const char* kConfig = R"(mechanism: bearing_wear
law: {wear_coefficient: 2.0e-5, feedback_severity: 0.05, coefficient_scatter: 0.3}
end_of_life_severity: 0.1
usage:
  mission_duration: 600
  segments:
    - {name: cycling, fraction: 1.0, ram_force: 5000, ram_speed: 0.012}
filter: {particles: 300}
prediction: {samples: 300, interval: 1800}
)";

constexpr const char* kScenario =
    R"(duty: {scenario: @EX@/prognostics/rtf/duty.yaml, segment_time: 600, settle_time: 10}
missions:
  - {name: heavy, fraction: 0.5, set: ["profiles.load.final=7000"]}
  - {name: light, fraction: 0.5, set: ["profiles.load.final=3000"]}
health_check:
  scenario: @EX@/prognostics/rtf/health-check.yaml
  diagnosis: @EX@/diagnosis/landing-gear.yaml
  interval: 1800
end_of_life: {severity: 0.1, tracking_tolerance: 0.002, required_lead: 3600}
max_service_time: 60000
thermal_step: 1.0
design_algorithm: prog.friction_trend
seed: 7
)";

class RtfCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("emaphm_rtf_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    config_ = Write("config.yaml", kConfig);
    scenario_ = Write("rtf.yaml", kScenario);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, std::string text) {
    for (std::size_t p; (p = text.find("@EX@")) != std::string::npos;)
      text.replace(p, 4, kExamples);
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  // `prognose evaluate` of a bad scenario: exit 2, `message` on stderr, no JSON written.
  void ExpectBadScenario(const std::string& scenario, const std::string& json,
                         const std::string& message) const {
    const CliResult r = Cli({"prognose", "evaluate", config_, "--scenario", scenario, "--runs", "1",
                             "--json", Path(json)});
    EXPECT_EQ(r.code, 2);
    EXPECT_THAT(r.err, HasSubstr(message));
    EXPECT_FALSE(fs::exists(Path(json)));
  }
  fs::path dir_;
  std::string config_, scenario_;
};

// Each trajectory ends at the exact crossing of the threshold, after its last health check; the
// measurements before it track the true severity within a few of their sigmas.
TEST_F(RtfCli, TrajectoryEndsAtTheExactCrossing) {
  EMAPHM_SKIP_UNDER_SANITIZERS(
      "long run-to-failure trajectories; workflow_run_to_failure_test runs their code");
  const prognostics::PrognosticsConfig config = prognostics::LoadPrognosticsConfig(config_);
  const workflow::RtfScenario scenario = workflow::LoadRunToFailureScenario(scenario_);
  const workflow::RunToFailureBench bench(scenario, config);
  const workflow::RtfTrajectory tr = workflow::SimulateRunToFailure(bench, 11);
  ASSERT_EQ(tr.cause, workflow::EndOfLifeCause::kSeverity);
  ASSERT_FALSE(tr.series.time.empty());
  EXPECT_LT(tr.series.time.back(), tr.end_of_life);
  EXPECT_LE(tr.end_of_life, tr.series.time.back() + scenario.check_interval);
  EXPECT_EQ(tr.checks, static_cast<int>(tr.series.time.size()));
  EXPECT_EQ(tr.segments, static_cast<int>(std::ceil(tr.end_of_life / scenario.segment_time)));
  for (std::size_t i = 0; i < tr.series.time.size(); ++i) {
    EXPECT_LT(tr.true_severity[i], 0.1);
    EXPECT_NEAR(tr.series.value[i], tr.true_severity[i], 0.003 + 5.0 * tr.series.sigma[i]);
    if (i > 0) {
      EXPECT_GT(tr.true_severity[i], tr.true_severity[i - 1]);
    }
  }
  // The healthy-unit usage has each mission's |F v| = F x 0.012 m/s within the cycle's
  // transients (10 %), heavier missions more.
  const auto& segs = bench.mission_usage().segments;
  ASSERT_EQ(segs.size(), 2u);
  EXPECT_NEAR(segs[0].point.ram_force, 7000 * 0.012, 0.1 * 7000 * 0.012);
  EXPECT_NEAR(segs[1].point.ram_force, 3000 * 0.012, 0.1 * 3000 * 0.012);
}

// Adaptive checking: once a check measures the detection severity the checks come every
// `after_detection.interval`; the unit's physics is unchanged (same missions, same segment runs,
// the damage exact in the cumulative stress), so its truth end of life is the fixed schedule's.
TEST_F(RtfCli, AdaptiveChecksAfterDetectionKeepThePhysics) {
  EMAPHM_SKIP_UNDER_SANITIZERS(
      "long run-to-failure trajectories; workflow_run_to_failure_test runs their code");
  std::string text = kScenario;
  text.replace(text.find("  interval: 1800\n"), 16,
               "  interval: 1800\n  after_detection: {severity: 0.02, interval: 300}\n");
  const prognostics::PrognosticsConfig config = prognostics::LoadPrognosticsConfig(config_);
  const workflow::RtfScenario fixed = workflow::LoadRunToFailureScenario(scenario_);
  const workflow::RtfScenario adaptive =
      workflow::LoadRunToFailureScenario(Write("adaptive.yaml", text));
  ASSERT_DOUBLE_EQ(adaptive.detected_check_interval, 300.0);
  const workflow::RtfTrajectory a =
      workflow::SimulateRunToFailure(workflow::RunToFailureBench(fixed, config), 11);
  const workflow::RtfTrajectory b =
      workflow::SimulateRunToFailure(workflow::RunToFailureBench(adaptive, config), 11);
  ASSERT_EQ(b.cause, workflow::EndOfLifeCause::kSeverity);
  EXPECT_NEAR(b.end_of_life, a.end_of_life, 1e-6 * a.end_of_life);
  EXPECT_EQ(b.segments, a.segments);
  const auto& t = b.series.time;
  std::size_t first = 0;
  while (first < t.size() && !(b.series.value[first] >= 0.02)) ++first;
  ASSERT_LT(first + 2, t.size()) << "detected too late for the test";
  for (std::size_t i = 1; i < t.size(); ++i) {
    EXPECT_NEAR(t[i] - t[i - 1], i <= first ? 1800.0 : 300.0, 1e-6) << i;
  }
  EXPECT_LE(b.end_of_life, t.back() + 300.0);
  EXPECT_GT(b.checks, a.checks);

  text.replace(text.find("interval: 300}"), 14, "interval: 700}");
  const std::string bad = Write("bad-adaptive.yaml", text);
  ExpectBadScenario(bad, "bad.json", "'health_check.after_detection.interval': must divide");
}

// Screw wear: the health check under a reversing load gives the lost-motion estimate of the
// backlash (no diagnosis estimate exists); it tracks the simulated screw's dead zone.
TEST_F(RtfCli, ScrewWearIsMeasuredByTheLostMotionIndicator) {
  EMAPHM_SKIP_UNDER_SANITIZERS(
      "long run-to-failure trajectories; workflow_run_to_failure_test runs their code");
  // k = 6.4e-5 (8x the bundled screw): the median unit reaches 100 um in about 3 h.
  const std::string config = Write("screw.yaml", R"(mechanism: screw_wear
law: {wear_coefficient: 6.4e-5, feedback_severity: 50.0e-6, coefficient_scatter: 0.3}
end_of_life_severity: 100.0e-6
usage:
  mission_duration: 600
  segments:
    - {name: cycling, fraction: 1.0, ram_force: 5000, ram_speed: 0.012}
filter: {particles: 300}
prediction: {samples: 300, interval: 1800}
)");
  std::string text = kScenario;
  text.replace(text.find("rtf/health-check.yaml"), 21, "rtf/health-check-screw.yaml");
  text.replace(text.find("severity: 0.1"), 13, "severity: 100.0e-6");
  const workflow::RtfScenario scenario =
      workflow::LoadRunToFailureScenario(Write("rtf-screw.yaml", text));
  const workflow::RunToFailureBench bench(scenario, prognostics::LoadPrognosticsConfig(config));
  const workflow::RtfTrajectory tr = workflow::SimulateRunToFailure(bench, 11);
  ASSERT_EQ(tr.cause, workflow::EndOfLifeCause::kSeverity);
  ASSERT_GE(tr.series.time.size(), 3u);
  for (std::size_t i = 0; i < tr.series.time.size(); ++i) {
    EXPECT_GT(tr.series.sigma[i], 0.0);
    EXPECT_LT(tr.series.sigma[i], 3.0e-6);
    EXPECT_NEAR(tr.series.value[i], tr.true_severity[i], 2.0e-6) << i;
  }
}

TEST_F(RtfCli, SameBytesWhateverTheThreadCount) {
  EMAPHM_SKIP_UNDER_SANITIZERS(
      "long run-to-failure trajectories; workflow_run_to_failure_test runs their code");
  const CliResult one = Cli({"prognose", "evaluate", config_, "--scenario", scenario_, "--runs",
                             "3", "--threads", "1", "--json", Path("one.json")});
  ASSERT_EQ(one.code, 0) << one.err;
  const CliResult two = Cli({"prognose", "evaluate", config_, "--scenario", scenario_, "--runs",
                             "3", "--threads", "2", "--json", Path("two.json")});
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_EQ(ReadText(Path("one.json")), ReadText(Path("two.json")));
  const nlohmann::json j = ReadJsonFile(Path("one.json"));
  EXPECT_EQ(j["source"], "simulated run-to-failure trajectories");
  EXPECT_EQ(j["runs"], 3);
  EXPECT_EQ(j["evaluated_runs"], 3);
  for (const char* key :
       {"alpha_lambda_pass_fraction", "relative_accuracy_median", "interval_coverage",
        "prognostic_horizon_fraction_median", "cumulative_relative_accuracy_median",
        "convergence_median", "end_of_life_causes", "warning", "per_run"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["end_of_life_causes"]["severity"], 3);
  // Per-run seeds come from the spec seed and the run index, not the first seed + r.
  EXPECT_NE(j["per_run"][0]["seed"], 7);
  int timely = 0;
  for (const auto& r : j["per_run"]) {
    const double lead = r["warning_lead_s"];
    EXPECT_GE(lead, 0.0);
    EXPECT_LE(lead, r["end_of_life_s"].get<double>());
    timely += lead >= 3600.0;
  }
  EXPECT_DOUBLE_EQ(j["warning"]["timely_probability"].get<double>(), timely / 3.0);
  EXPECT_EQ(j["warning"]["algorithm"], "prog.friction_trend");
  // Back into the design model: the coverage analysis uses the measured timely-warning
  // probability as prog.friction_trend's pd.
  const CliResult design = Cli({"design", "analyze", kExamples + "/models/ema-generic.yaml", "-a",
                                "coverage", "--measured", Path("one.json"), "-o", Path("a.txt")});
  ASSERT_EQ(design.code, 0) << design.err;
  const std::string table = ReadText(Path("a.txt"));
  const std::size_t row = table.find("\nprog.friction_trend ");
  ASSERT_NE(row, std::string::npos) << table;
  EXPECT_NE(table.substr(row, 80).find(fmt::format("0.850 {:>9.3f}", timely / 3.0)),
            std::string::npos)
      << table.substr(row, 120);
  // Another spec seed gives other units.
  const CliResult other = Cli({"prognose", "evaluate", config_, "--scenario", scenario_, "--runs",
                               "1", "--first-seed", "8", "--json", Path("other.json")});
  ASSERT_EQ(other.code, 0) << other.err;
  EXPECT_NE(ReadJsonFile(Path("other.json"))["per_run"][0]["seed"], j["per_run"][0]["seed"]);
}

TEST_F(RtfCli, BadScenarioExitsTwoWithLocationAndNoOutput) {
  std::string bad = kScenario;
  bad.replace(bad.find("interval: 1800"), 14, "intervall: 1800");
  const std::string path = Write("bad.yaml", bad);
  ExpectBadScenario(path, "bad.json", path + ":8:3: 'health_check.intervall'");

  bad = kScenario;
  bad.replace(bad.find("profiles.load.final=3000"), 24, "profiles.load.finl=3000");
  const std::string path2 = Write("bad2.yaml", bad);
  ExpectBadScenario(path2, "bad2.json", "finl");

  const CliResult both = Cli({"prognose", "evaluate", config_, "--synthetic", "--scenario",
                              scenario_, "--json", Path("both.json")});
  EXPECT_EQ(both.code, 2);
  EXPECT_THAT(both.err, HasSubstr("either --synthetic"));
  EXPECT_FALSE(fs::exists(Path("both.json")));
}

}  // namespace
}  // namespace emaphm
