// `emaphm prognose run|evaluate` end to end: on a real diagnosis output of a simulated bearing
// wear, determinism, the JSON contract of the issue, and bad input (exit 2, a location, no
// partial output).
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
#include "emaphm/io/csv.h"

namespace emaphm {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kSource = EMAPHM_SOURCE_DIR;

using test::CliResult;

CliResult Cli(const std::vector<std::string>& args) { return test::RunCliCaptured(args); }

std::string ReadText(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// A linear bearing wear from t = 0: friction 0.15 x t / 40 (the scenario's fault profile) meets
// the threshold 0.12 at t = 32 s. The law below is pure Archard at 100 W with
// k = 0.15 / 40 / (c rho P / H) = 0.00375 x 7e9 / (1e8 x 0.3 x 100) = 8.75e-3; its between-unit
// scatter (0.5) keeps the prior wide. Overlapping diagnosis windows (1 s long, 0.25 s apart)
// are correlated, so sigma_scale = 2 = sqrt(window / step).
constexpr const char* kBearingConfig = R"(mechanism: bearing_wear
law: {wear_coefficient: 8.75e-3, feedback_severity: 0}
end_of_life_severity: 0.12
usage:
  segments:
    - {name: test, fraction: 1.0, ram_force: 2000, ram_speed: 0.05}
filter: {sigma_scale: 2}
prediction: {interval: 2}
)";

class PrognoseCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = (fs::temp_directory_path() / ("emaphm_prog_" + std::to_string(::getpid()))).string();
    fs::create_directories(dir_);
    std::ofstream(dir_ + "/bearing.yaml") << kBearingConfig;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  // A small severity series as CSV (time, severity, sigma under the given names).
  static std::string WriteSeries(const std::string& name, const std::string& severity,
                                 int rows = 50) {
    TimeSeries ts;
    std::vector<double> v, s;
    for (int k = 1; k <= rows; ++k) {
      ts.time().push_back(k);
      v.push_back(0.002 * k);
      s.push_back(0.002);
    }
    ts.Add(severity, "1", "", v);
    ts.Add(severity + ".sigma", "1", "", s);
    const std::string path = dir_ + "/" + name;
    io::WriteTimeSeriesCsv(path, ts);
    return path;
  }

  static std::string dir_;
};
std::string PrognoseCli::dir_;

// One test (the simulation and diagnosis take a few seconds, and every test is its own
// process): the run, its contract, and a byte-identical rerun.
TEST_F(PrognoseCli, RunOnADiagnosisOutputPredictsTheEndOfLifeDeterministically) {
  const CliResult sim =
      Cli({"simulate", kSource + "/examples/diagnosis/scenarios/bearing-wear.yaml", "-o",
           dir_ + "/bw.h5", "--set", "faults.0.profile.points=[[0, 0], [40, 1]]"});
  ASSERT_EQ(sim.code, 0) << sim.err;
  const CliResult diag = Cli({"diagnose", "run", kSource + "/examples/diagnosis/landing-gear.yaml",
                              dir_ + "/bw.h5", "-o", dir_ + "/diag.h5"});
  ASSERT_EQ(diag.code, 0) << diag.err;
  auto run = [&](const std::string& tag) {
    const CliResult r =
        Cli({"prognose", "run", dir_ + "/bearing.yaml", dir_ + "/diag.h5", "-o",
             dir_ + "/run" + tag + ".csv", "--truth-eol", "32", "--summary-json",
             dir_ + "/run" + tag + ".json"});
    EXPECT_EQ(r.code, 0) << r.err;
  };
  run("1");
  run("2");
  EXPECT_EQ(ReadText(dir_ + "/run1.json"), ReadText(dir_ + "/run2.json"));
  EXPECT_EQ(ReadText(dir_ + "/run1.csv"), ReadText(dir_ + "/run2.csv"));
  const nlohmann::json j = ReadJsonFile(dir_ + "/run1.json");
  ASSERT_GE(j["predictions"].size(), 15u);
  for (const char* key : {"time_s", "rul_median_s", "rul_lower_s", "rul_upper_s"}) {
    EXPECT_TRUE(j["predictions"][0].contains(key)) << key;
  }
  // Predicted end of life (median at the last prediction before 31 s) within 10 % of 32 s.
  double eol_at_31 = 0.0;
  for (const auto& p : j["predictions"]) {
    if (p["time_s"].get<double>() < 31.0) eol_at_31 = p["end_of_life_median_s"].get<double>();
  }
  EXPECT_NEAR(eol_at_31, 32.0, 3.2);
  ASSERT_TRUE(j.contains("end_of_life_s"));
  const nlohmann::json& m = j["metrics"];
  for (const char* key : {"prognostic_horizon_s", "relative_accuracy",
                          "cumulative_relative_accuracy", "convergence", "alpha_lambda"}) {
    EXPECT_TRUE(m.contains(key)) << key;
  }
  EXPECT_TRUE(m["relative_accuracy"].contains("0.5"));
  EXPECT_EQ(m["alpha_lambda"]["alpha"].get<double>(), 0.2);
  EXPECT_EQ(m["alpha_lambda"]["lambda"].size(), m["alpha_lambda"]["pass"].size());
  EXPECT_GT(m["relative_accuracy"]["0.5"].get<double>(), 0.7);
  EXPECT_GT(m["prognostic_horizon_s"].get<double>(), 16.0);  // half the life
  // The prediction series has the RUL quantiles.
  const TimeSeries series = io::ReadTimeSeriesCsv(dir_ + "/run1.csv");
  ASSERT_NE(series.Find("prog.rul.median"), nullptr);
  EXPECT_EQ(series.size(), j["predictions"].size());
}

struct BadCase {
  const char* name;
  std::string config;                 // YAML text
  std::string extra;                  // extra option (--truth-eol value) or ""
  std::vector<std::string> expected;  // substrings of the message
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class PrognoseBadInput : public PrognoseCli, public ::testing::WithParamInterface<BadCase> {};

TEST_P(PrognoseBadInput, ExitCode2WithLocationAndNoOutput) {
  const BadCase& c = GetParam();
  const std::string cfg = dir_ + "/bad_" + c.name + ".yaml";
  std::ofstream(cfg) << c.config;
  const std::string data =
      WriteSeries(std::string("bad_") + c.name + ".csv", "diag.severity.bearing_wear");
  const std::string out = dir_ + "/bad.csv", json = dir_ + "/bad.json";
  std::vector<std::string> args = {"prognose", "run", cfg, data, "-o", out, "--summary-json", json};
  if (!c.extra.empty()) {
    args.push_back("--truth-eol");
    args.push_back(c.extra);
  }
  const CliResult r = Cli(args);
  EXPECT_EQ(r.code, 2) << r.err;
  for (const auto& s : c.expected) EXPECT_THAT(r.err, HasSubstr(s));
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(json));
}

const std::string kGood = kBearingConfig;
std::string Replace(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, PrognoseBadInput,
    ::testing::Values(
        BadCase{"unknown_key",
                Replace(kGood, "filter: {sigma_scale: 2}", "filter: {sigma_scal: 2}"),
                "",
                {"bad_unknown_key.yaml:7:", "'filter.sigma_scal': unknown key", "sigma_scale"}},
        BadCase{"mechanism",
                Replace(kGood, "bearing_wear", "bearing_waer"),
                "",
                {"bad_mechanism.yaml:1:", "unknown value 'bearing_waer'", "bearing_wear"}},
        BadCase{"law_value",
                Replace(kGood, "wear_coefficient: 8.75e-3", "wear_coefficient: -1"),
                "",
                {"bad_law_value.yaml:2:", "wear_coefficient"}},
        BadCase{"fractions",
                Replace(kGood, "fraction: 1.0", "fraction: 0.7"),
                "",
                {"bad_fractions.yaml:6:", "sum to 1"}},
        BadCase{"no_threshold",
                Replace(kGood, "end_of_life_severity: 0.12\n", ""),
                "",
                {"bad_no_threshold.yaml", "end_of_life_severity"}},
        BadCase{"missing_channel",
                Replace(kGood, "filter:", "data: {severity: diag.severity.bearing_waer}\nfilter:"),
                "",
                {"bad_missing_channel.csv", "diag.severity.bearing_waer", "channel not found",
                 "did you mean 'diag.severity.bearing_wear'"}},
        BadCase{"truth_after", kGood, "80", {"--truth-eol 80", "outside the data", "50 s"}},
        BadCase{"truth_before", kGood, "0.5", {"--truth-eol 0.5", "outside the data"}},
        BadCase{"truth_nan", kGood, "nan", {"outside the data"}}),
    [](const ::testing::TestParamInfo<BadCase>& p) { return std::string(p.param.name); });

TEST_F(PrognoseCli, UnwritableOutputIsBadInputBeforeWork) {
  const std::string data = WriteSeries("ok.csv", "diag.severity.bearing_wear");
  const CliResult r = Cli({"prognose", "run", dir_ + "/bearing.yaml", data, "--summary-json",
                           dir_ + "/no/such/dir/x.json"});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("does not exist"));
  const CliResult f = Cli({"prognose", "run", dir_ + "/bearing.yaml", data, "-o", dir_ + "/x.txt",
                           "--summary-json", dir_ + "/x.json"});
  EXPECT_EQ(f.code, 2);
  EXPECT_THAT(f.err, HasSubstr("cannot tell the format"));
}

// A short synthetic evaluation: the issue's keys, and the same bytes whatever the thread count.
TEST_F(PrognoseCli, EvaluateSyntheticIsDeterministicAcrossThreads) {
  const std::string cfg = dir_ + "/eval.yaml";
  std::ofstream(cfg) << ReadText(kSource + "/examples/prognostics/screw-wear.yaml")
                     << "\n# test: coarser measurements\n";
  std::string text = ReadText(cfg);
  text = Replace(text, "measurement_interval: 60", "measurement_interval: 600");
  std::ofstream(cfg) << text;
  auto run = [&](const std::string& threads, const std::string& json) {
    const CliResult r = Cli({"prognose", "evaluate", cfg, "--synthetic", "--runs", "6", "--threads",
                             threads, "--json", json});
    EXPECT_EQ(r.code, 0) << r.err;
  };
  run("1", dir_ + "/e1.json");
  run("3", dir_ + "/e3.json");
  EXPECT_EQ(ReadText(dir_ + "/e1.json"), ReadText(dir_ + "/e3.json"));
  const nlohmann::json j = ReadJsonFile(dir_ + "/e1.json");
  EXPECT_EQ(j["runs"].get<int>(), 6);
  for (const char* key : {"alpha_lambda_pass_fraction", "interval_coverage",
                          "relative_accuracy_median", "prognostic_horizon_fraction_median"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_TRUE(j["alpha_lambda_pass_fraction"].contains("0.5"));
  EXPECT_TRUE(j["interval_coverage"].contains("0.9"));
  // Without --synthetic (simulator run-to-failure is not there yet): bad input, no file.
  const CliResult r = Cli({"prognose", "evaluate", cfg, "--json", dir_ + "/e4.json"});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("--synthetic"));
  EXPECT_FALSE(fs::exists(dir_ + "/e4.json"));
}

TEST_F(PrognoseCli, BundledExamplesLoad) {
  for (const char* name : {"bearing-wear", "screw-wear", "winding-insulation"}) {
    const CliResult r =
        Cli({"prognose", "evaluate", kSource + "/examples/prognostics/" + name + ".yaml",
             "--synthetic", "--runs", "1", "--json", dir_ + "/ex.json"});
    EXPECT_EQ(r.code, 0) << name << ": " << r.err;
  }
}

}  // namespace
}  // namespace emaphm
