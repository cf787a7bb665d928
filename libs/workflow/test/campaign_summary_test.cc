// Campaign scoring: one run's score against its detections; the summary's counts, confusion
// matrix and severity errors on hand-made run records (the statistics themselves are tested in
// core/test/statistics_test.cc).
#include "emaphm/workflow/campaign_summary.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace emaphm::workflow {
namespace {

CampaignSpec Spec() {
  CampaignSpec s;
  s.onset.time = 5.0;
  DiagnosisOutputLink w;
  w.output = "winding_short";
  w.failure_modes = {"motor.winding_short"};
  w.algorithm = "diag.winding_estimator";
  w.severity = {-1.0, 1.0};
  s.outputs = {w};
  return s;
}

TEST(CampaignScoring, ScoresOneRunAgainstTheInjectedTruth) {
  RunRecord r;
  r.run.failure_mode = "motor.winding_short";
  r.run.severity = 0.8;  // truth 1 - 0.8 = 0.2
  // A false alarm before onset, an unknown alarm, then the correct output twice.
  const std::vector<Detection> d = {{"bearing_wear", 2.0, 2.5, 3.0, 0.9, 0.1, 0.0},
                                    {"unknown", 5.5, 6.0, -1, 0.99, 0.0, 0.0},
                                    {"winding_short", 6.0, 6.75, 8.0, 0.8, 0.17, 0.01},
                                    {"winding_short", 9.0, 9.5, -1, 0.95, 0.21, 0.02}};
  ScoreRun(Spec(), d, 20.0, &r);
  EXPECT_EQ(r.false_alarms, 1);
  EXPECT_DOUBLE_EQ(r.fault_free_s, 5.0);
  EXPECT_TRUE(r.detected);
  EXPECT_DOUBLE_EQ(r.detection_delay_s, 1.0);  // the unknown alarm, 6.0 - 5
  EXPECT_EQ(r.isolated_output, "winding_short");
  EXPECT_TRUE(r.isolated_correct);
  EXPECT_DOUBLE_EQ(r.isolation_delay_s, 1.75);
  EXPECT_DOUBLE_EQ(r.estimated_severity, 0.21);  // the last estimate of the correct output
  EXPECT_DOUBLE_EQ(r.truth_severity, 0.2);

  RunRecord h;  // healthy: every alarm is false, over the whole run
  ScoreRun(Spec(), d, 20.0, &h);
  EXPECT_EQ(h.false_alarms, 4);
  EXPECT_DOUBLE_EQ(h.fault_free_s, 20.0);
  EXPECT_FALSE(h.detected);

  RunRecord m;  // inserted, only an unknown alarm: detected, isolated "unknown", not correct
  m.run.failure_mode = "motor.winding_short";
  m.run.severity = 0.9;
  ScoreRun(Spec(), {d[1]}, 20.0, &m);
  EXPECT_TRUE(m.detected);
  EXPECT_EQ(m.isolated_output, "unknown");
  EXPECT_FALSE(m.isolated_correct);
  EXPECT_TRUE(std::isnan(m.estimated_severity));
}

TEST(CampaignScoring, IsolationIsTheConclusionAndAnAmbiguityGroupIsReportedAsSuch) {
  CampaignSpec spec = Spec();
  for (const char* o : {"demagnetization", "backlash", "position_sensor"}) {
    DiagnosisOutputLink l;
    l.output = o;
    l.failure_modes = {std::string("m.") + o};
    l.algorithm = "a";
    l.severity = {1.0, 0.0};
    spec.outputs.push_back(l);
  }
  // Demagnetisation: a winding alarm of full confidence first (cleared), then the isolator's
  // demagnetization, active at the end: the conclusion is demagnetization, though the first
  // episode was as confident.
  RunRecord d;
  d.run.failure_mode = "m.demagnetization";
  ScoreRun(spec,
           {{"winding_short", 5.5, 6.0, 7.0, 1.0, 0.1, 0.01},
            {"demagnetization", 6.5, 7.0, -1, 1.0, 0.05, 0.01}},
           20.0, &d);
  EXPECT_EQ(d.isolated_output, "demagnetization");
  EXPECT_TRUE(d.isolated_correct);
  EXPECT_DOUBLE_EQ(d.isolation_delay_s, 2.0);
  // Nothing active at the end: the last confirmed specific episode.
  RunRecord c;
  c.run.failure_mode = "m.demagnetization";
  ScoreRun(spec,
           {{"demagnetization", 5.5, 6.0, 9.0, 0.9, 0.05, 0.01},
            {"winding_short", 9.5, 10.0, 12.0, 0.7, 0.1, 0.01},
            {"unknown", 13.0, 13.5, -1, 1.0, 0.0, 0.0}},
           20.0, &c);
  EXPECT_EQ(c.isolated_output, "winding_short");
  EXPECT_FALSE(c.isolated_correct);
  // Backlash under a one-sided load: the group {position_sensor, backlash} at the end.
  RunRecord b;
  b.run.failure_mode = "m.backlash";
  ScoreRun(spec,
           {{"position_sensor", 5.2, 5.5, -1, 1.0, 1e-4, 1e-6},
            {"backlash", 5.2, 5.5, -1, 1.0, 2e-4, 2e-6}},
           20.0, &b);
  EXPECT_EQ(b.isolated_output, "backlash+position_sensor");
  EXPECT_TRUE(b.isolated_correct);
  // In the summary the group is isolation but not isolation alone, and has its own column.
  b.status = d.status = c.status = RunStatus::kOk;
  const CampaignSummary s = SummarizeCampaign({b, d, c}, spec.outputs);
  ASSERT_EQ(s.modes.size(), 2u);
  for (const ModeSummary& m : s.modes) {
    if (m.id == "m.backlash") {
      EXPECT_EQ(m.all.isolated, 1);
      EXPECT_EQ(m.all.isolated_unique, 0);
      EXPECT_DOUBLE_EQ(m.all.unique_isolation_probability, 0.0);
    } else {
      EXPECT_EQ(m.all.isolated, 1);
      EXPECT_EQ(m.all.isolated_unique, 1);
      EXPECT_DOUBLE_EQ(m.all.isolation_probability, 0.5);
    }
  }
  const auto col = std::find(s.confusion_columns.begin(), s.confusion_columns.end(),
                             "backlash+position_sensor");
  ASSERT_NE(col, s.confusion_columns.end());
  EXPECT_EQ(s.confusion[0][static_cast<std::size_t>(col - s.confusion_columns.begin())], 1);
}

RunRecord Fault(double severity, bool detected, double delay, double estimate, RunStatus st) {
  RunRecord r;
  r.run.failure_mode = "motor.winding_short";
  r.run.severity = severity;
  r.envelope = "nominal";
  r.status = st;
  r.detected = detected;
  r.detection_delay_s = delay;
  r.isolated_output = detected ? "winding_short" : "none";
  r.isolated_correct = detected;
  r.truth_severity = 1.0 - severity;
  r.estimated_severity = estimate;
  return r;
}

TEST(CampaignScoring, SummaryCountsRatesAndConfusion) {
  std::vector<RunRecord> runs = {
      Fault(0.8, true, 1.0, 0.25, RunStatus::kOk), Fault(0.8, true, 3.0, 0.15, RunStatus::kOk),
      Fault(0.9, false, NAN, NAN, RunStatus::kOk), Fault(0.9, true, 2.0, 0.1, RunStatus::kOk),
      Fault(0.9, false, NAN, NAN, RunStatus::kDiverged)};
  RunRecord h;
  h.envelope = "nominal";
  h.fault_free_s = 1800.0;
  h.false_alarms = 1;
  h.detections = {{"bearing_wear", 1, 2, 3, 0.5, 0.1, 0.0}};
  runs.push_back(h);
  h.false_alarms = 0;
  h.detections.clear();
  runs.push_back(h);
  const CampaignSummary s = SummarizeCampaign(runs, Spec().outputs);
  ASSERT_EQ(s.modes.size(), 1u);
  const DetectionFigures& f = s.modes[0].all;
  EXPECT_EQ(f.runs, 5);
  EXPECT_EQ(f.scored, 4);  // the diverged run is not scored
  EXPECT_DOUBLE_EQ(f.detection_probability, 0.75);
  EXPECT_DOUBLE_EQ(f.median_delay_s, 2.0);
  EXPECT_NEAR(f.p90_delay_s, 2.8, 1e-12);  // 2 + 0.8 * (3 - 2)
  // errors 0.25-0.2 = 0.05, 0.15-0.2 = -0.05, 0.1-0.1 = 0: RMSE sqrt(0.005/3), bias 0.
  EXPECT_NEAR(f.severity_rmse, std::sqrt(0.005 / 3.0), 1e-12);
  EXPECT_NEAR(f.severity_bias, 0.0, 1e-12);
  ASSERT_EQ(s.modes[0].levels.size(), 2u);
  EXPECT_DOUBLE_EQ(s.modes[0].levels[0].first, 0.8);
  EXPECT_DOUBLE_EQ(s.modes[0].levels[0].second.detection_probability, 1.0);
  EXPECT_DOUBLE_EQ(s.modes[0].levels[1].second.detection_probability, 0.5);
  // healthy: 1 alarm in 1 h; upper bound 4.744 per h.
  EXPECT_DOUBLE_EQ(s.healthy.hours, 1.0);
  EXPECT_DOUBLE_EQ(s.healthy.rate_per_h, 1.0);
  EXPECT_NEAR(s.healthy.rate_upper_95_per_h, 4.743865, 1e-5);
  EXPECT_EQ(s.by_status.at("diverged"), 1);
  // confusion rows: the mode, healthy; columns: none, winding_short, bearing_wear, ...
  ASSERT_EQ(s.confusion_rows.size(), 2u);
  EXPECT_EQ(s.confusion[0][0], 1);  // missed
  EXPECT_EQ(s.confusion[0][1], 3);  // isolated as winding_short
  EXPECT_EQ(s.confusion[1][0], 1);  // healthy, no alarm
  EXPECT_EQ(s.confusion[1][2], 1);  // healthy, bearing_wear alarm
  const nlohmann::json j = CampaignSummaryToJson(s);
  EXPECT_EQ(j["kind"], "emaphm.campaign_summary");
  EXPECT_EQ(j["failure_modes"]["motor.winding_short"]["runs"], 5);
  EXPECT_DOUBLE_EQ(j["failure_modes"]["motor.winding_short"]["detection_probability"], 0.75);
  EXPECT_EQ(j["failure_modes"]["motor.winding_short"]["detection_interval"].size(), 2u);
  EXPECT_DOUBLE_EQ(j["healthy"]["false_alarm_rate_upper_95_per_h"].get<double>(),
                   s.healthy.rate_upper_95_per_h);
  EXPECT_DOUBLE_EQ(j["algorithms"]["diag.winding_estimator"]["detection_probability"], 0.75);
}

}  // namespace
}  // namespace emaphm::workflow
