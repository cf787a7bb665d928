// Thresholds from healthy statistics (hand-worked), persistence logic, isolation and
// confidence on constructed window estimates.
#include "emaphm/diagnosis/detection.h"

#include <gtest/gtest.h>

#include <cmath>

namespace emaphm::diagnosis {
namespace {

TEST(Detection, NormalQuantileMatchesTables) {
  EXPECT_NEAR(NormalQuantile(0.975), 1.959963985, 1e-8);
  EXPECT_NEAR(NormalQuantile(0.999), 3.090232306, 1e-8);
  EXPECT_NEAR(NormalQuantile(1e-6), -4.753424309, 1e-7);
  EXPECT_NEAR(NormalCdf(NormalQuantile(0.3)), 0.3, 1e-9);
}

TEST(Detection, ThresholdForTargetFalseAlarmRate) {
  // 0.1 alarms/h over 5 indicators with a window every 0.25 s (14400 per hour):
  // q = 0.1 / (5 * 14400) = 1.3889e-6 -> one-sided z = 4.6866; two-sided (q/2) z = 4.8266.
  std::array<HealthyStats, kNumIndicators> s{};
  for (auto& h : s) {
    h.windows = 1000;
    h.stddev = 0.01;
    h.max_abs_deviation = 0.03;
  }
  DetectionOptions o;
  o.min_threshold.fill(0.0);
  const Thresholds th = SetThresholds(s, o, 0.25);
  EXPECT_NEAR(th.window_probability, 1.3889e-6, 1e-9);
  EXPECT_NEAR(th.z, 4.6866, 2e-4);
  EXPECT_NEAR(th.h[kIndWinding], 0.046866, 2e-6);
  EXPECT_NEAR(th.h[kIndBias], 0.048266, 2e-6);
  // The max-deviation margin dominates when the healthy tail is heavier than Gaussian.
  s[kIndFriction].max_abs_deviation = 0.05;
  EXPECT_NEAR(SetThresholds(s, o, 0.25).h[kIndFriction], 1.25 * 0.05, 1e-12);
  // The floor dominates when healthy data are very clean.
  o.min_threshold[kIndGain] = 0.2;
  EXPECT_DOUBLE_EQ(SetThresholds(s, o, 0.25).h[kIndGain], 0.2);
}

WindowEstimate Window(double kappa, double coulomb, double bias, bool identifiable = true) {
  WindowEstimate e;
  e.electrical_identifiable = identifiable;
  e.position_identifiable = true;
  e.value = {kappa, coulomb, 0.0, 1.0, 1.0, bias};
  e.sigma = {0.001, 0.001, 0.0, 0.01, 1e-4, 1e-5};
  e.rms_torque = e.rms_power = e.rms_position = 1.0;
  if (!identifiable) {
    e.value[kKappa] = e.value[kCoulomb] = NAN;
  }
  return e;
}

TEST(Detection, PersistenceConfirmsClearsAndHoldsThroughUnidentifiableWindows) {
  ReducedModelParams m;  // k_t 0.5, I_max 7 -> capacity 3.5 N m; tau_c0 0.02
  Thresholds th;
  th.h = {0.05, 0.01, 2e-4, 0.005, 3.0};
  th.stddev = {0.01, 0.002, 3e-5, 1e-3, 0.3};
  DetectionOptions o;
  o.persistence = 2;
  Detector det(th, o);
  // kappa 0.97 -> winding indicator 3 * 0.03 = 0.09 > 0.05.
  EXPECT_FALSE(det.Step(m, Window(0.97, 0.02, 0.0)).alarm[kIndWinding]);  // 1st exceedance
  const WindowDiagnosis d2 = det.Step(m, Window(0.97, 0.02, 0.0));        // 2nd: confirmed
  EXPECT_TRUE(d2.alarm[kIndWinding]);
  EXPECT_TRUE(d2.mode_active[kModeWindingShort]);
  EXPECT_FALSE(d2.mode_active[kModeBearingWear]);
  EXPECT_EQ(d2.mode_mask, 1);
  EXPECT_NEAR(d2.severity[kModeWindingShort], 0.09, 1e-12);
  EXPECT_NEAR(d2.severity_sigma[kModeWindingShort], 0.003, 1e-12);
  // Confidence Phi((0.09 - 0.05) / sqrt(0.003^2 + 0.01^2)) = Phi(3.83).
  EXPECT_NEAR(d2.confidence[kModeWindingShort], NormalCdf(0.04 / std::sqrt(9e-6 + 1e-4)), 1e-12);
  // A non-identifiable window holds the alarm.
  EXPECT_TRUE(det.Step(m, Window(NAN, NAN, 0.0, false)).alarm[kIndWinding]);
  // Below clear_ratio * h (0.7 * 0.05 = 0.035) twice -> cleared.
  EXPECT_TRUE(det.Step(m, Window(0.995, 0.02, 0.0)).alarm[kIndWinding]);
  EXPECT_FALSE(det.Step(m, Window(0.995, 0.02, 0.0)).alarm[kIndWinding]);
}

TEST(Detection, IsolationFollowsThePatternOfDeviatingParameters) {
  ReducedModelParams m;
  Thresholds th;
  th.h = {0.05, 0.01, 2e-4, 0.005, 3.0};
  DetectionOptions o;
  o.persistence = 1;
  Detector det(th, o);
  // Friction +0.07 N m = 0.02 of capacity, bias 0.5 mm: bearing wear and position sensor.
  const WindowDiagnosis d = det.Step(m, Window(1.0, 0.09, 5e-4));
  EXPECT_FALSE(d.mode_active[kModeWindingShort]);
  EXPECT_TRUE(d.mode_active[kModeBearingWear]);
  EXPECT_TRUE(d.mode_active[kModePositionSensor]);
  EXPECT_FALSE(d.mode_active[kModeUnknown]);
  EXPECT_NEAR(d.severity[kModeBearingWear], 0.07 / 3.5, 1e-12);
  EXPECT_NEAR(d.severity[kModePositionSensor], 5e-4, 1e-15);
  // A large unexplained residual alone is "unknown".
  WindowEstimate e = Window(1.0, 0.02, 0.0);
  e.rms_torque = 10.0;
  const WindowDiagnosis u = det.Step(m, e);
  EXPECT_TRUE(u.mode_active[kModeUnknown]);
}

TEST(Detection, SignificanceThresholdFromTheCalibrationWindows) {
  // z_window = max(z, max_margin * max healthy |d - mean| / sigma): 4.6866 for a healthy
  // max |z| of 3, 1.25 * 5 = 6.25 for 5; none for the residual.
  std::array<HealthyStats, kNumIndicators> s{};
  for (auto& h : s) h.stddev = 0.01;
  s[kIndWinding].max_abs_z = 3.0;
  s[kIndFriction].max_abs_z = 5.0;
  s[kIndResidual].max_abs_z = 9.0;
  const Thresholds th = SetThresholds(s, DetectionOptions{}, 0.25);
  EXPECT_NEAR(th.z_window[kIndWinding], 4.6866, 2e-4);
  EXPECT_DOUBLE_EQ(th.z_window[kIndFriction], 6.25);
  EXPECT_DOUBLE_EQ(th.z_window[kIndResidual], 0.0);
}

// The significance-gate tests: h per indicator, z_window 5 on all but the residual.
Thresholds GatedThresholds() {
  Thresholds th;
  th.h = {0.05, 0.01, 2e-4, 0.005, 3.0};
  th.z_window = {5.0, 5.0, 5.0, 5.0, 0.0};
  return th;
}

DetectionOptions PersistenceTwo() {
  DetectionOptions o;
  o.persistence = 2;
  return o;
}

// A window whose kappa sigma 0.0065 (sigma_w 0.0195) gives a detection limit 5 sigma_w = 0.0975
// above the winding threshold h = 0.05: it cannot resolve h.
WindowEstimate WeakWindow(double kappa) {
  WindowEstimate w = Window(kappa, 0.02, 0.0);
  w.sigma[kKappa] = 0.0065;
  return w;
}

TEST(Detection, AnExceedanceMustBeSignificantInItsOwnWindow) {
  ReducedModelParams m;
  Detector det(GatedThresholds(), PersistenceTwo());
  // kappa 0.97: d_w = 0.09 > h. With sigma_kappa 0.001 (sigma_w 0.003): 0.09 > 5 * 0.003,
  // exceeds. With sigma_kappa 0.0065 (sigma_w 0.0195, detection limit 0.0975 > h = 0.05): the
  // window cannot resolve the threshold and holds the state (neither exceeds nor clears).
  const WindowEstimate weak = WeakWindow(0.97);
  EXPECT_FALSE(det.Step(m, weak).exceed[kIndWinding]);
  EXPECT_FALSE(det.Step(m, weak).alarm[kIndWinding]);
  EXPECT_TRUE(det.Step(m, Window(0.97, 0.02, 0.0)).exceed[kIndWinding]);
  EXPECT_TRUE(det.Step(m, Window(0.97, 0.02, 0.0)).alarm[kIndWinding]);
  const WindowEstimate healthy_weak = WeakWindow(1.0);
  for (int k = 0; k < 4; ++k) EXPECT_TRUE(det.Step(m, healthy_weak).alarm[kIndWinding]);
  // A window that resolves h (sigma_w 0.009, limit 0.045 <= 0.05) decides: d_w = 0.06 > h
  // exceeds (and is then also > 5 sigma_w), d_w = 0.03 does not.
  WindowEstimate mid = Window(0.98, 0.02, 0.0);  // d_w = 0.06
  mid.sigma[kKappa] = 0.003;                     // sigma_w = 0.009
  EXPECT_TRUE(det.Step(m, mid).exceed[kIndWinding]);
  mid.value[kKappa] = 0.99;  // d_w = 0.03
  EXPECT_FALSE(det.Step(m, mid).exceed[kIndWinding]);
}

TEST(Detection, AWindowThatCannotResolveTheThresholdStillShowsALargeExceedance) {
  ReducedModelParams m;
  Detector det(GatedThresholds(), PersistenceTwo());
  // sigma_kappa 0.0065: sigma_w 0.0195, detection limit 5 sigma_w = 0.0975 > h = 0.05.
  // kappa 0.9: d_w = 0.3 > 0.0975, significant in the window itself: it exceeds (a light-load
  // window seeing a 30 % short), and two of them confirm.
  const WindowEstimate weak_short = WeakWindow(0.9);
  EXPECT_TRUE(det.Step(m, weak_short).exceed[kIndWinding]);
  // A weak window with d_w = 0.09 < 0.0975 holds the count (neither exceeds nor resets it).
  const WindowEstimate weak_small = WeakWindow(0.97);
  const WindowDiagnosis held = det.Step(m, weak_small);
  EXPECT_FALSE(held.exceed[kIndWinding]);
  EXPECT_FALSE(held.alarm[kIndWinding]);
  EXPECT_TRUE(det.Step(m, weak_short).alarm[kIndWinding]);  // second exceeding window
  // Healthy but weak (d_w = 0 < h but not resolved): holds the alarm, does not clear it.
  const WindowEstimate healthy_weak = WeakWindow(1.0);
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(det.Step(m, healthy_weak).alarm[kIndWinding]);
  // Resolving healthy windows clear it after the persistence.
  EXPECT_TRUE(det.Step(m, Window(1.0, 0.02, 0.0)).alarm[kIndWinding]);
  EXPECT_FALSE(det.Step(m, Window(1.0, 0.02, 0.0)).alarm[kIndWinding]);
}

TEST(Detection, PowerResidualEntersWithItsFitWeight) {
  ReducedModelParams m;
  WindowEstimate e = Window(1.0, 0.02, 0.0);
  e.rms_torque = 0.9;
  e.rms_position = 1.1;
  e.rms_power = 6.0;  // unweighted normalised RMS
  e.power_weight = 0.1;
  EXPECT_DOUBLE_EQ(ComputeIndicators(m, e).value[kIndResidual], 1.1);
  e.power_weight = 1.0;
  EXPECT_DOUBLE_EQ(ComputeIndicators(m, e).value[kIndResidual], 6.0);
}

}  // namespace
}  // namespace emaphm::diagnosis

namespace emaphm::diagnosis {
namespace {

// A 1 s window ending at t_end.
WindowEstimate WindowAt(double t_end, double kappa, double coulomb) {
  WindowEstimate e = Window(kappa, coulomb, 0.0);
  e.t_start = t_end - 1.0;
  e.t_end = t_end;
  return e;
}

TEST(Detection, AFrictionStepInsideTheWindowsDoesNotConfirmAWindingShort) {
  ReducedModelParams m;  // capacity 3.5 N m, tau_c0 0.02
  Thresholds th;
  th.h = {0.05, 0.01, 2e-4, 0.005, 3.0};
  DetectionOptions o = PersistenceTwo();
  o.common_onset = 1.0;
  Detector det(th, o);
  Detector plain(th, PersistenceTwo());
  // Friction step of 2 % of capacity at t = 20: the two windows that straddle it (ending 20.5 and
  // 20.75, both starting before the common onset 20.5) read kappa 0.97 (d_w 0.09 > h 0.05) with
  // d_f 0.008 (raised: > 0.7 h = 0.007, below h); the plain detector confirms a winding short.
  const double tau1 = 0.02 + 0.02 * 3.5;
  const WindowEstimate straddle[] = {WindowAt(20.5, 0.97, 0.02 + 0.008 * 3.5),
                                     WindowAt(20.75, 0.97, 0.02 + 0.008 * 3.5)};
  for (const WindowEstimate& w : straddle) {
    const WindowDiagnosis d = det.Step(m, w);
    EXPECT_FALSE(d.alarm[kIndWinding]);
    EXPECT_FALSE(d.exceed[kIndWinding]);
    (void)plain.Step(m, w);
  }
  EXPECT_TRUE(plain.Step(m, WindowAt(21.0, 0.97, 0.02 + 0.008 * 3.5)).alarm[kIndWinding]);
  // Once kappa reads 1 again (d_w 0, no longer raised) friction decides: d_f 0.02 > h twice.
  EXPECT_TRUE(det.Step(m, WindowAt(21.25, 1.0, tau1)).exceed[kIndFriction]);
  const WindowDiagnosis d = det.Step(m, WindowAt(21.5, 1.0, tau1));
  EXPECT_TRUE(d.alarm[kIndFriction]);
  EXPECT_FALSE(d.alarm[kIndWinding]);
  EXPECT_EQ(d.mode_mask, 1 << kModeBearingWear);
}

TEST(Detection, AWindingShortWithoutFrictionChangeIsNotHeldByTheCommonOnsetRule) {
  ReducedModelParams m;
  Thresholds th;
  th.h = {0.05, 0.01, 2e-4, 0.005, 3.0};
  DetectionOptions o = PersistenceTwo();
  o.common_onset = 1.0;
  Detector det(th, o);
  // kappa 0.95 (d_w 0.15) with the friction estimate at 0.5 % of capacity (below 0.7 h = 0.7 %):
  // confirmed at the second window, as without the rule.
  EXPECT_FALSE(det.Step(m, WindowAt(20.5, 0.95, 0.02 + 0.005 * 3.5)).alarm[kIndWinding]);
  EXPECT_TRUE(det.Step(m, WindowAt(20.75, 0.95, 0.02 + 0.005 * 3.5)).alarm[kIndWinding]);
  // A severe short whose onset window also raises the friction estimate (d_w 0.25, d_f 0.033): the
  // exceedance is deferred, through a window that identifies nothing, and credited when the next
  // deciding window (friction back to normal) shows the short: confirmed there, as without the
  // rule, and no bearing-wear alarm.
  Detector severe(th, o);
  EXPECT_FALSE(severe.Step(m, WindowAt(20.5, 1.0 - 0.25 / 3.0, 0.02 + 0.033 * 3.5)).exceed[kIndWinding]);
  WindowEstimate none = WindowAt(20.75, 1.0, 0.02);
  none.electrical_identifiable = false;
  none.value[kKappa] = none.value[kCoulomb] = NAN;
  EXPECT_FALSE(severe.Step(m, none).alarm[kIndWinding]);
  const WindowDiagnosis ds = severe.Step(m, WindowAt(24.0, 1.0 - 0.37 / 3.0, 0.02 + 0.004 * 3.5));
  EXPECT_TRUE(ds.alarm[kIndWinding]);
  EXPECT_EQ(ds.mode_mask, 1 << kModeWindingShort);
  // A friction rise that begins more than common_onset after the winding's (a second fault) is
  // not a common onset: both decide.
  Detector two(th, o);
  (void)two.Step(m, WindowAt(20.5, 0.95, 0.02));
  (void)two.Step(m, WindowAt(20.75, 0.95, 0.02));
  for (double t = 21.0; t < 22.0; t += 0.25) (void)two.Step(m, WindowAt(t, 0.95, 0.02));
  (void)two.Step(m, WindowAt(22.0, 0.95, 0.02 + 0.02 * 3.5));
  const WindowDiagnosis d = two.Step(m, WindowAt(22.25, 0.95, 0.02 + 0.02 * 3.5));
  EXPECT_TRUE(d.alarm[kIndWinding]);
  EXPECT_TRUE(d.alarm[kIndFriction]);
}

}  // namespace
}  // namespace emaphm::diagnosis
