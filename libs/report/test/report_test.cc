#include "emaphm/report/report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "emaphm/core/error.h"
#include "emaphm/io/csv.h"

namespace emaphm::report {
namespace {

namespace fs = std::filesystem;

class ReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("emaphm-report-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    const std::string p = (dir_ / name).string();
    std::ofstream(p) << text;
    return p;
  }
  fs::path dir_;
};

// Every data value of a figure's spec, recursively.
void CollectNumbers(const nlohmann::json& j, std::vector<double>* out) {
  if (j.is_number()) out->push_back(j.get<double>());
  if (j.is_structured()) {
    for (const auto& v : j) CollectNumbers(v, out);
  }
}

nlohmann::json Spec(const Report& r, const std::string& name_part) {
  for (const auto& f : r.figures) {
    if (f.name.find(name_part) != std::string::npos) return nlohmann::json::parse(f.vega_lite);
  }
  ADD_FAILURE() << "no figure " << name_part;
  return {};
}

const char* kRig = R"({"schema": "emaphm.validation.rig/1",
  "protocol": {"false_alarm_target": 0.05, "folds": 2, "mode": "leave-one-run-out", "test_cycles": 40},
  "detectors": {
    "good": {"description": "d1", "false_alarm_rate": 0.04, "false_alarms": 2, "healthy_cycles": 50,
             "detection_rate": {"stage1": 0.5, "stage2": 1.0},
             "detection_counts": {"stage1": {"cycles": 10, "detected": 5}, "stage2": {"cycles": 10, "detected": 10}},
             "isolation_accuracy": 0.9,
             "isolation_confusion": {"classes": ["a", "b"], "matrix": [[9, 1], [1, 9]]}},
    "noisy": {"description": "d2", "false_alarm_rate": 0.08, "false_alarms": 4, "healthy_cycles": 50,
              "detection_rate": {"stage1": 0.9, "stage2": 1.0},
              "detection_counts": {"stage1": {"cycles": 10, "detected": 9}, "stage2": {"cycles": 10, "detected": 10}},
              "isolation_accuracy": 0.5,
              "isolation_confusion": {"classes": ["a", "b"], "matrix": [[5, 5], [5, 5]]}}}})";

TEST_F(ReportTest, RigValidationFlagsTheDetectorAboveItsFalseAlarmTarget) {
  const Report r = BuildReport({Write("rig.json", kRig)}, {});
  ASSERT_EQ(r.figures.size(), 3u);
  ASSERT_EQ(r.failing.size(), 1u);  // 8 % > 5 %; 4 % is within
  EXPECT_NE(r.failing[0].find("noisy: false-alarm rate = 8.0 %"), std::string::npos)
      << r.failing[0];
  // Detection heat map: one cell per detector and stage, the rates as given.
  const auto cells = Spec(r, "detection-rate")["data"]["values"];
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(cells[0]["detector"], "good");
  EXPECT_EQ(cells[0]["rate"], 0.5);
  EXPECT_EQ(cells[0]["cycles"], "5 of 10");
  // Confusion: row shares, 9 of 10 -> 0.9.
  const auto conf = Spec(r, "isolation-confusion")["data"]["values"];
  ASSERT_EQ(conf.size(), 8u);
  EXPECT_EQ(conf[0]["fraction"], 0.9);
  EXPECT_EQ(conf[0]["row"], "good · a");
}

// A campaign summary (emaphm campaign summary --json): one point per mode and level with its
// interval, and the confusion matrix as row shares.
constexpr const char* kCampaign = R"({"kind": "emaphm.campaign_summary", "campaign": "c",
  "runs": {"planned": 6, "stored": 6},
  "failure_modes": {"motor.winding_short": {"runs_scored": 4, "detection_probability": 0.75,
      "detection_interval": [0.3, 0.95], "isolation_probability": 0.5, "median_delay_s": 1.0,
      "p90_delay_s": 1.5, "severity_rmse": 0.01,
      "levels": [{"severity": 0.9, "runs_scored": 2, "detection_probability": 0.5,
                  "detection_interval": [0.09, 0.91]},
                 {"severity": 0.8, "runs_scored": 2, "detection_probability": 1.0,
                  "detection_interval": [0.34, 1.0]}]}},
  "healthy": {"runs": 2, "hours": 0.01, "false_alarms": 0, "false_alarm_rate_per_h": 0,
              "false_alarm_rate_upper_95_per_h": 299.6},
  "confusion": {"rows": ["motor.winding_short", "healthy"], "columns": ["none", "winding_short"],
                "counts": [[1, 3], [2, 0]]}})";

TEST_F(ReportTest, CampaignSectionPlotsDetectionAgainstSeverityAndTheConfusion) {
  const Report r = BuildReport({Write("campaign.json", kCampaign)}, {});
  ASSERT_EQ(r.figures.size(), 2u);
  const auto pts = Spec(r, "campaign-detection")["data"]["values"];
  ASSERT_EQ(pts.size(), 2u);
  EXPECT_EQ(pts[0]["mode"], "motor.winding_short");
  EXPECT_EQ(pts[0]["severity"], 0.9);
  EXPECT_EQ(pts[0]["pd"], 0.5);
  EXPECT_EQ(pts[1]["hi"], 1.0);
  const auto conf = Spec(r, "campaign-confusion")["data"]["values"];
  ASSERT_EQ(conf.size(), 4u);
  EXPECT_EQ(conf[1]["fraction"], 0.75);  // 3 of 4 isolated as winding_short
  EXPECT_EQ(conf[2]["fraction"], 1.0);   // healthy: both runs without alarm
}

// `diagnose evaluate`'s confusion matrix: the columns the evaluation has, in its order, and the
// row shares over all of them (a window isolated as jam counts in its row's total).
TEST_F(ReportTest, EvaluationConfusionHasEveryIsolatedClassOfTheEvaluation) {
  const std::string cm = R"("confusion_matrix": {
    "healthy": {"healthy": 8, "winding_short": 0, "bearing_wear": 0, "position_sensor": 0,
                "unknown": 0, "demagnetization": 0, "backlash": 0, "jam": 2, "multiple": 0},
    "winding_short": {"healthy": 1, "winding_short": 3, "bearing_wear": 0, "position_sensor": 0,
                      "unknown": 0, "demagnetization": 0, "backlash": 0, "jam": 0, "multiple": 0},
    "bearing_wear": {"healthy": 0, "winding_short": 0, "bearing_wear": 1, "position_sensor": 0,
                     "unknown": 0, "demagnetization": 0, "backlash": 0, "jam": 3, "multiple": 0},
    "position_sensor": {"healthy": 0, "winding_short": 0, "bearing_wear": 0, "position_sensor": 2,
                        "unknown": 0, "demagnetization": 0, "backlash": 2, "jam": 0, "multiple": 0}},
    "false_alarms": {}, "detection_delay": {})";
  const Report r = BuildReport({Write("eval.json", "{" + cm + "}")}, {});
  const auto conf = Spec(r, "confusion")["data"]["values"];
  ASSERT_EQ(conf.size(), 4u * 9u);
  EXPECT_EQ(conf[7]["predicted"], "jam");
  EXPECT_EQ(conf[7]["fraction"], 0.2);       // healthy: 2 of 10 windows isolated as jam
  EXPECT_EQ(conf[2 * 9 + 7]["fraction"], 0.75);  // bearing wear: 3 of 4 as jam
  EXPECT_EQ(conf[3 * 9 + 6]["predicted"], "backlash");
  // An older evaluation without the later modes: only its own columns.
  const std::string old_cm = R"({"confusion_matrix": {
    "healthy": {"healthy": 4, "winding_short": 0, "bearing_wear": 0, "position_sensor": 0,
                "unknown": 0, "multiple": 0}}, "false_alarms": {}, "detection_delay": {}})";
  const Report o = BuildReport({Write("old.json", old_cm)}, {});
  const auto oc = Spec(o, "confusion")["data"]["values"];
  ASSERT_EQ(oc.size(), 4u * 6u);
  EXPECT_EQ(oc[5]["predicted"], "multiple");
}

TEST_F(ReportTest, SameInputsGiveTheSameBytes) {
  const std::string p = Write("rig.json", kRig);
  const Report a = BuildReport({p}, {});
  const Report b = BuildReport({p}, {});
  EXPECT_EQ(a.html, b.html);
  EXPECT_GT(a.html.size(), 500000u);  // the inlined vega bundles
  EXPECT_NE(a.html.find("<meta name=\"emaphm-figures\" content=\"3\">"), std::string::npos);
}

TEST_F(ReportTest, SimulationSeriesIsDecimatedKeepingThePeakAndShadesTheFault) {
  TimeSeries ts;
  const int n = 20000;
  for (int i = 0; i < n; ++i) ts.time().push_back(1e-3 * i);
  std::vector<double> x(n), truth(n, 1.0);
  for (int i = 0; i < n; ++i) x[i] = 0.05 + 0.01 * std::sin(1e-3 * i);
  x[12345] = 0.5;                                     // a one-sample peak
  for (int i = 5000; i < 10000; ++i) truth[i] = 0.8;  // gain fault active on [5, 10) s
  ts.Add("test.sensor.ram_position", "m", "", x);
  ts.Add("fault.test.motor.phase_a.turns_fraction.gain", "1", "", truth);
  ts.metadata()["scenario.name"] = "unit";
  const std::string p = (dir_ / "run.csv").string();
  io::WriteTimeSeriesCsv(p, ts);
  ReportOptions o;
  o.max_points = 500;
  const Report r = BuildReport({p}, o);
  ASSERT_EQ(r.figures.size(), 2u);  // channels, fault truth
  const auto panel = Spec(r, "channels")["vconcat"][0];
  const auto& shade = panel["layer"][0]["data"]["values"];
  ASSERT_EQ(shade.size(), 1u);
  EXPECT_EQ(shade[0]["x0"], 5.0);
  EXPECT_EQ(shade[0]["x1"], 10.0);
  const auto& series = panel["layer"][1]["data"]["values"][0];
  EXPECT_LE(series["y"].size(), 500u);
  std::vector<double> ys;
  CollectNumbers(series["y"], &ys);
  EXPECT_EQ(*std::max_element(ys.begin(), ys.end()), 0.5);
  EXPECT_NE(r.html.find("min/max envelope"), std::string::npos);
}

TEST_F(ReportTest, UnrecognisedInputNamesTheFile) {
  const std::string p =
      Write("other.json", R"({"format": "emaphm-diagnosis-calibration", "x": 1})");
  try {
    (void)BuildReport({p}, {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(p), std::string::npos) << what;
    EXPECT_NE(what.find("not recognised"), std::string::npos) << what;
    EXPECT_NE(what.find("design analysis JSON"), std::string::npos) << what;  // what it accepts
  }
}

TEST_F(ReportTest, MalformedJsonNamesLineAndColumn) {
  const std::string p =
      Write("bad.json", "{\n  \"schema\": \"emaphm.design.analysis/1\",\n  x\n}\n");
  try {
    (void)BuildReport({p}, {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.mark().file, p);
    EXPECT_EQ(e.mark().line, 3);
  }
}

TEST_F(ReportTest, UnsupportedSchemaVersionIsBadInput) {
  const std::string p = Write("d.json", R"({"schema": "emaphm.design.analysis/2"})");
  EXPECT_THROW((void)BuildReport({p}, {}), InputError);
}

TEST_F(ReportTest, TimeSeriesWithoutEmaphmMetadataIsNotRecognised) {
  const std::string p = Write("rec.csv", "time [s],x [m]\n0,1\n1,2\n");
  EXPECT_THROW((void)BuildReport({p}, {}), InputError);
}

TEST_F(ReportTest, DesignCriticalityHeatMapHasOneCellPerSeverityAndLevel) {
  nlohmann::json j = {{"schema", "emaphm.design.analysis/1"},
                      {"model", {{"name", "m"}, {"counts", {{"failure_modes", 2}}}}}};
  nlohmann::json matrix = nlohmann::json::array();
  for (int sev = 1; sev <= 4; ++sev) {
    for (const char* l : {"A", "B"}) {
      nlohmann::json modes = nlohmann::json::array();
      if (sev == 2 && l[0] == 'A') modes = {"m1", "m2"};
      matrix.push_back({{"severity", sev},
                        {"level", l},
                        {"region", sev < 3 ? "high" : "low"},
                        {"modes", modes}});
    }
  }
  j["criticality"] = {{"method", "rate_limits"},
                      {"levels", {{{"name", "A"}}, {{"name", "B"}}}},
                      {"matrix", matrix},
                      {"high_risk", {"m1", "m2"}}};
  const Report r = BuildReport({Write("design.json", j.dump())}, {});
  const auto cells = Spec(r, "criticality-matrix")["data"]["values"];
  ASSERT_EQ(cells.size(), 8u);
  EXPECT_EQ(cells[2]["severity"], "II (2)");
  EXPECT_EQ(cells[2]["count"], 2);
  EXPECT_EQ(cells[2]["lines"], nlohmann::json({"2 mode(s)", "m1", "m2"}));
  // Analyses absent from the file are said, not silently skipped.
  EXPECT_EQ(r.notes.size(), 4u);
}

// A prognose run summary with the truth: two predictions at 1 h and 2 h of an end of life at
// 5 h. True RUL 4 h and 3 h; alpha 0.2 gives the band [3.2, 4.8] h and [2.4, 3.6] h.
const char* kPrognoseRun = R"({"schema": "emaphm.prognostics.run/1", "mechanism": "bearing_wear",
  "fault_target": "test.bearing.friction_gain", "severity_unit": "1", "end_of_life_severity": 0.5,
  "interval_probability": 0.9,
  "predictions": [
    {"time_s": 3600, "rul_median_s": 14400, "rul_lower_s": 10800, "rul_upper_s": 18000,
     "severity_mean": 0.1, "severity_sd": 0.01},
    {"time_s": 7200, "rul_median_s": 9000, "rul_lower_s": 7200, "rul_upper_s": 12600,
     "severity_mean": 0.2, "severity_sd": 0.02}],
  "end_of_life_s": 16200, "end_of_life_lower_s": 14400, "end_of_life_upper_s": 19800,
  "truth_end_of_life_s": 18000,
  "metrics": {"relative_accuracy": {"0.5": 0.75}, "prognostic_horizon_s": 14400,
              "prognostic_horizon_fraction": 0.8, "cumulative_relative_accuracy": 0.9,
              "convergence": 0.3,
              "alpha_lambda": {"alpha": 0.2, "beta": 0.5, "lambda": [0.0, 0.5, 1.0],
                               "pass": [true, false, null], "probability": [0.7, 0.4, null]}}})";

TEST_F(ReportTest, PrognosticsRunConeHasTheTrueRulAndItsAlphaBand) {
  const Report r = BuildReport({Write("rul.json", kPrognoseRun)}, {});
  ASSERT_EQ(r.figures.size(), 3u);
  const auto cone = Spec(r, "rul-cone")["data"]["values"];
  ASSERT_EQ(cone.size(), 2u);
  EXPECT_EQ(cone[0]["t"], 1.0);
  EXPECT_EQ(cone[0]["median"], 4.0);
  EXPECT_EQ(cone[0]["truth"], 4.0);
  EXPECT_DOUBLE_EQ(cone[0]["alpha_lo"].get<double>(), 3.2);
  EXPECT_DOUBLE_EQ(cone[0]["alpha_hi"].get<double>(), 4.8);
  EXPECT_DOUBLE_EQ(cone[1]["alpha_lo"].get<double>(), 2.4);
  // Alpha-lambda: the unevaluated lambda (null) is left out; pass/fail as given.
  const auto al = Spec(r, "alpha-lambda")["data"]["values"];
  ASSERT_EQ(al.size(), 2u);
  EXPECT_EQ(al[0]["result"], "pass");
  EXPECT_EQ(al[1]["result"], "fail");
  // Severity band: mean +- 2 sd.
  const auto sev = Spec(r, "severity-track")["data"]["values"];
  EXPECT_DOUBLE_EQ(sev[1]["lo"].get<double>(), 0.16);
  // RA 0.75 < 0.8 fails its target; the horizon (80 % of life) meets its own.
  ASSERT_EQ(r.failing.size(), 1u);
  EXPECT_NE(r.failing[0].find("relative accuracy at lambda 0.5"), std::string::npos)
      << r.failing[0];
}

TEST_F(ReportTest, PrognosticsEvaluationFlagsMiscalibratedIntervals) {
  const std::string eval = R"({"schema": "emaphm.prognostics.evaluation/1",
    "source": "synthetic-law trajectories", "mechanism": "insulation", "runs": 100,
    "evaluated_runs": 98, "alpha": 0.2, "beta": 0.5,
    "alpha_lambda_pass_fraction": {"0.5": 0.95, "0.9": 0.99},
    "relative_accuracy_median": {"0.5": 0.9, "0.9": 0.95},
    "interval_coverage": {"0.5": 0.49, "0.9": 0.80},
    "prognostic_horizon_fraction_median": 0.7})";
  const Report r = BuildReport({Write("eval.json", eval)}, {});
  ASSERT_EQ(r.figures.size(), 2u);
  ASSERT_EQ(r.failing.size(), 1u);  // 80 % coverage of the 90 % interval; the rest meet
  EXPECT_NE(r.failing[0].find("coverage of the 90 % interval"), std::string::npos) << r.failing[0];
  EXPECT_EQ(Spec(r, "lambda")["data"]["values"].size(), 4u);
  const std::string future = R"({"schema": "emaphm.prognostics.evaluation/2"})";
  EXPECT_THROW((void)BuildReport({Write("future.json", future)}, {}), InputError);
}

TEST_F(ReportTest, TitleIsEscaped) {
  ReportOptions o;
  o.title = "a </script><b>";
  const Report r = BuildReport({Write("rig.json", kRig)}, o);
  EXPECT_EQ(r.html.find("</script><b>"), std::string::npos);
  EXPECT_NE(r.html.find("a &lt;/script&gt;&lt;b&gt;"), std::string::npos);
}

}  // namespace
}  // namespace emaphm::report
