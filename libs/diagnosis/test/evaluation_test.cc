// Evaluation metrics on a hand-built run: truth channels and per-window results whose delays,
// errors, false alarms and confusion counts are worked out by hand.
#include "emaphm/diagnosis/evaluation.h"

#include <gtest/gtest.h>

#include <cmath>

#include "emaphm/diagnosis/diagnosis_json.h"

namespace emaphm::diagnosis {
namespace {

// 10 s at 100 Hz; phase-a turns fraction 0.7 (severity 0.3) from t = 4 s, no other fault.
TimeSeries Truth() {
  TimeSeries ts;
  std::vector<double> g;
  for (int k = 0; k <= 1000; ++k) {
    ts.time().push_back(0.01 * k);
    g.push_back(0.01 * k >= 4.0 ? 0.7 : 1.0);
  }
  ts.Add("fault.test.motor.phase_a.turns_fraction.gain", "1", "", g);
  return ts;
}

// Windows [t, t + 1] every 0.5 s; winding severity estimate = truth mean + 0.02 (steady
// windows), alarm from the window ending at 5.0 s; one bearing alarm at the 2.0 s window.
DiagnosisResult Result() {
  DiagnosisResult r;
  for (double t0 = 0.0; t0 + 1.0 <= 10.0 + 1e-9; t0 += 0.5) {
    WindowRecord w;
    w.estimate.t_start = t0;
    w.estimate.t_end = t0 + 1.0;
    const double truth = t0 >= 4.0 ? 0.3 : (t0 + 1.0 <= 4.0 ? 0.0 : NAN);
    w.diagnosis.severity = {std::isfinite(truth) ? truth + 0.02 : 0.15, 0.0, 0.0, 0.0};
    // From t0 = 7.0 the windows do not resolve the severity, and their error is 0.1.
    w.diagnosis.severity_resolved.fill(t0 < 7.0 - 1e-9);
    if (t0 >= 7.0 - 1e-9) w.diagnosis.severity[0] = truth + 0.1;
    // The tracked severity of the steady faulty windows is off by 0.01 (the others: the window's).
    w.diagnosis.severity_tracked = w.diagnosis.severity;
    if (t0 >= 4.0 - 1e-9) w.diagnosis.severity_tracked[0] = truth + 0.01;
    w.diagnosis.mode_active[kModeWindingShort] = w.estimate.t_end >= 5.0 - 1e-9;
    w.diagnosis.mode_active[kModeBearingWear] = std::abs(w.estimate.t_end - 2.0) < 1e-9;
    r.windows.push_back(w);
  }
  return r;
}

TEST(Evaluation, HandWorkedMetrics) {
  EvaluationOptions ev;  // FS winding 0.5 (default), mild below 0.15, detect level 0.05
  ev.full_scale = {1.0, 0.2, 0.005};
  const EvaluationTotals t = EvaluateRun(Result(), Truth(), DiagnosisOptions{}, ev);
  // Onset at 4.0 s, first alarm at the window ending at 5.0 s: delay 1.0 s, reaching 0.3 FS.
  ASSERT_EQ(t.onsets[0], 1);
  ASSERT_EQ(t.delays[0].size(), 1u);
  EXPECT_NEAR(t.delays[0][0], 1.0, 1e-9);
  EXPECT_EQ(t.delays_moderate[0].size(), 1u);
  EXPECT_EQ(t.missed[0], 0);
  // Steady faulty windows: t0 = 4.0 ... 9.0 -> 11 windows (severe class), error 0.02 in the 6
  // resolved ones (t0 = 4.0 ... 6.5) and 0.1 in the 5 others (t0 = 7.0 ... 9.0): RMSE over all
  // sqrt((6 * 0.02^2 + 5 * 0.1^2) / 11) = 0.069019, over the resolved 0.02.
  EXPECT_EQ(t.n_severe[0], 11);
  EXPECT_NEAR(std::sqrt(t.sq_err_severe[0] / t.n_severe[0]), 0.069019, 1e-6);
  EXPECT_EQ(t.n_severe_resolved[0], 6);
  EXPECT_NEAR(std::sqrt(t.sq_err_severe_resolved[0] / t.n_severe_resolved[0]), 0.02, 1e-12);
  // Healthy windows: t0 = 0 ... 2.5 -> 6 windows with error 0.02 (nominal class); the window
  // [3, 4] includes the sample at t = 4.0 where the fault is on, so it is neither.
  EXPECT_EQ(t.n_nominal[0], 6);
  // The bearing alarm at 2.0 s has no bearing fault: one false alarm over 10 s of bearing-free
  // time; the winding alarm is not false.
  EXPECT_EQ(t.false_alarms[kModeBearingWear], 1);
  EXPECT_EQ(t.false_alarms[kModeWindingShort], 0);
  EXPECT_NEAR(t.fault_free_seconds[1], 10.0, 0.02);
  EXPECT_NEAR(t.healthy_seconds, 4.0, 0.02);
  // Confusion: healthy windows (6): 5 predicted healthy, 1 bearing (the 1.0-2.0 window).
  // Winding windows (11, truth active throughout): t0 = 4.0 (end 5.0) onwards all alarmed.
  EXPECT_EQ(t.confusion[0][0], 5);
  EXPECT_EQ(t.confusion[0][2], 1);
  EXPECT_EQ(t.confusion[1][1], 11);
  const auto j = EvaluationToJson(t, ev);
  EXPECT_NEAR(j["isolation"]["accuracy_of_detected"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(j["severity"]["winding_short"]["rmse_moderate_severe_pct_fs"].get<double>(), 6.9019,
              1e-4);
  EXPECT_NEAR(
      j["severity"]["winding_short"]["rmse_moderate_severe_resolved_pct_fs"].get<double>(), 2.0,
      1e-9);
  EXPECT_EQ(j["severity"]["winding_short"]["windows_moderate_severe_resolved"].get<int>(), 6);
  // The tracked severity over the same 11 windows: error 0.01 in each, 1 % of full scale.
  EXPECT_NEAR(j["severity"]["winding_short"]["rmse_moderate_severe_tracked_pct_fs"].get<double>(),
              1.0, 1e-9);
  EXPECT_NEAR(j["severity"]["winding_short"]["max_abs_error_moderate_severe_tracked"].get<double>(),
              0.01, 1e-12);
  // One onset: median and 90th percentile of the delays are that delay.
  EXPECT_NEAR(j["detection_delay"]["winding_short"]["all"]["median_s"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(j["detection_delay"]["winding_short"]["all"]["p90_s"].get<double>(), 1.0, 1e-9);
  // The last window [9, 10]: tracked severity 0.31 against 0.3, relative error 1/30; the bearing
  // and the sensor have no fault there, so no final error.
  ASSERT_EQ(t.final_relative_error[0].size(), 1u);
  EXPECT_NEAR(t.final_relative_error[0][0], 0.01 / 0.3, 1e-9);
  EXPECT_TRUE(t.final_relative_error[1].empty());
  EXPECT_EQ(j["final_severity"]["winding_short"]["runs"].get<int>(), 1);
  EXPECT_NEAR(j["final_severity"]["winding_short"]["median_relative_error"].get<double>(),
              0.01 / 0.3, 1e-9);
  EXPECT_EQ(j["final_severity"]["winding_short"]["runs_within_5pct"].get<int>(), 1);
  EXPECT_EQ(j["final_severity"]["bearing_wear"]["runs"].get<int>(), 0);
  // Healthy time 4 s with one false alarm (bearing at 2.0 s): the exact 95 % upper bound of the
  // rate is chi2_0.95(4) / 2 = 4.743865 per 4 s = 4269.5 per hour.
  const auto& any = j["false_alarms"]["any_mode_in_healthy_time"];
  EXPECT_EQ(any["count"].get<int>(), 1);
  EXPECT_NEAR(any["per_hour_upper_95"].get<double>() / (4.743865 * 3600.0 / 4.0), 1.0, 0.01);
}

// Merged runs: the delay median and 90th percentile interpolate between order statistics, and
// the final errors of the runs are pooled.
TEST(Evaluation, MergedDelaysAndFinalErrors) {
  EvaluationTotals a, b, c;
  a.delays[0] = {0.5, 2.0};
  b.delays[0] = {1.0};
  c.delays[0] = {4.0};
  a.onsets[0] = 2;
  b.onsets[0] = 1;
  c.onsets[0] = 2;
  c.missed[0] = 1;
  a.final_relative_error[2] = {0.01};
  b.final_relative_error[2] = {0.08};
  a.Merge(b);
  a.Merge(c);
  const auto j = EvaluationToJson(a, EvaluationOptions{});
  const auto& d = j["detection_delay"]["winding_short"];
  EXPECT_EQ(d["onsets"].get<int>(), 5);
  EXPECT_EQ(d["missed"].get<int>(), 1);
  // Sorted 0.5, 1.0, 2.0, 4.0: median at position 1.5 -> 1.5; 90 % at 2.7 -> 2.0 + 0.7 * 2.0.
  EXPECT_NEAR(d["all"]["median_s"].get<double>(), 1.5, 1e-12);
  EXPECT_NEAR(d["all"]["p90_s"].get<double>(), 3.4, 1e-12);
  const auto& f = j["final_severity"]["position_sensor"];
  EXPECT_EQ(f["runs"].get<int>(), 2);
  EXPECT_NEAR(f["median_relative_error"].get<double>(), 0.045, 1e-12);
  EXPECT_NEAR(f["max_relative_error"].get<double>(), 0.08, 1e-12);
  EXPECT_EQ(f["runs_within_5pct"].get<int>(), 1);
}

// A fault the evaluation has no mode for (a jam: `fault.test.screw.jam_force.offset` from 6 s)
// makes its time unhealthy: the jam alarm raised at the window ending at 7.0 s is not a false
// alarm, the healthy time is 6 s (not 10), and its windows leave the confusion matrix. The
// bearing alarm at 2.0 s, before the jam, still counts.
TEST(Evaluation, AFaultOfAnotherTargetIsNotHealthyTime) {
  TimeSeries ts;
  std::vector<double> jam;
  for (int k = 0; k <= 1000; ++k) {
    ts.time().push_back(0.01 * k);
    jam.push_back(0.01 * k >= 6.0 ? 20000.0 : 0.0);
  }
  ts.Add("fault.test.screw.jam_force.offset", "N", "", jam);
  ts.Add("fault.test.sensor.motor_angle.gain", "1", "", std::vector<double>(1001, 1.0));  // neutral
  DiagnosisResult r;
  for (double t0 = 0.0; t0 + 1.0 <= 10.0 + 1e-9; t0 += 0.5) {
    WindowRecord w;
    w.estimate.t_start = t0;
    w.estimate.t_end = t0 + 1.0;
    w.diagnosis.mode_active[kModeJam] = w.estimate.t_end >= 7.0 - 1e-9;
    w.diagnosis.mode_active[kModeBearingWear] = std::abs(w.estimate.t_end - 2.0) < 1e-9;
    r.windows.push_back(w);
  }
  const EvaluationTotals t = EvaluateRun(r, ts, DiagnosisOptions{}, EvaluationOptions{});
  EXPECT_EQ(t.false_alarms[kModeJam], 0);
  EXPECT_EQ(t.false_alarms[kModeBearingWear], 1);
  EXPECT_EQ(t.false_alarms_any, 1);
  EXPECT_NEAR(t.healthy_seconds, 6.0, 0.02);
  EXPECT_NEAR(t.fault_free_seconds[1], 10.0, 0.02);  // no bearing fault at all
  // Windows wholly before 6 s ([0, 1] ... [5, 6]: 11, the last includes the sample at 6.0, so
  // 10) form the healthy row; the others are left out.
  int healthy_row = 0;
  for (int j = 0; j < EvaluationTotals::kPredicted; ++j) healthy_row += t.confusion[0][j];
  EXPECT_EQ(healthy_row, 10);
  EXPECT_EQ(t.runs_with_mode[kModeJam], 1);
}

}  // namespace
}  // namespace emaphm::diagnosis
