// Thresholds from healthy statistics (hand-worked), persistence logic, isolation and
// confidence on constructed window estimates.
#include "emaphm/diagnosis/detection.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "emaphm/core/random.h"
#include "emaphm/diagnosis/phase_asymmetry.h"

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

TEST(Detection, SequentialConfirmationWeighsEachExceedanceByItsLevel) {
  // h_w = 0.05, z_window 5; sigma_kappa 0.001 (sigma_w 0.003) resolves h, so the level is h and
  // u = d_w / 0.05; a weak window (sigma_w 0.0195) has the level 5 * 0.0195 = 0.0975.
  ReducedModelParams m;
  DetectionOptions o = PersistenceTwo();
  o.sequential = true;
  {
    // kappa 0.96: d_w = 0.12, u = 2.4 >= 2: confirmed by the one window (counting: the second).
    Detector seq(GatedThresholds(), o), count(GatedThresholds(), PersistenceTwo());
    EXPECT_TRUE(seq.Step(m, Window(0.96, 0.02, 0.0)).alarm[kIndWinding]);
    EXPECT_FALSE(count.Step(m, Window(0.96, 0.02, 0.0)).alarm[kIndWinding]);
    EXPECT_TRUE(count.Step(m, Window(0.96, 0.02, 0.0)).alarm[kIndWinding]);
  }
  {
    // Marginal: kappa 0.98, d_w = 0.06, u = 1.2; then kappa 0.99, d_w = 0.03 < h resets the
    // evidence; then 1.2 again (not confirmed: 1.2 < 2), a held weak window (0.09 < 0.0975),
    // and 1.2 + 1.2 = 2.4 >= 2 confirms, as the count of two does.
    Detector det(GatedThresholds(), o);
    EXPECT_FALSE(det.Step(m, Window(0.98, 0.02, 0.0)).alarm[kIndWinding]);
    EXPECT_FALSE(det.Step(m, Window(0.99, 0.02, 0.0)).alarm[kIndWinding]);
    EXPECT_FALSE(det.Step(m, Window(0.98, 0.02, 0.0)).alarm[kIndWinding]);
    EXPECT_FALSE(det.Step(m, WeakWindow(0.97)).alarm[kIndWinding]);
    EXPECT_TRUE(det.Step(m, Window(0.98, 0.02, 0.0)).alarm[kIndWinding]);
  }
  {
    // A weak window is weighed against its own level: kappa 0.95, d_w = 0.15, u = 0.15 / 0.0975
    // = 1.54 (not alone); kappa 0.93, d_w = 0.21, u = 2.15 >= 2 confirms alone.
    Detector det(GatedThresholds(), o);
    EXPECT_FALSE(det.Step(m, WeakWindow(0.95)).alarm[kIndWinding]);
    Detector det2(GatedThresholds(), o);
    EXPECT_TRUE(det2.Step(m, WeakWindow(0.93)).alarm[kIndWinding]);
  }
  {
    // The residual (no window sigma) counts 1 per exceedance whatever its size: 9 > 3 * h.
    Detector det(GatedThresholds(), o);
    WindowEstimate e = Window(1.0, 0.02, 0.0);
    e.rms_torque = 9.0;
    EXPECT_FALSE(det.Step(m, e).alarm[kIndResidual]);
    EXPECT_TRUE(det.Step(m, e).alarm[kIndResidual]);
  }
}

TEST(Detection, TheSeverityIsResolvedOnlyWhereTheWindowResolvesTheThreshold) {
  // z_window 5, h_w = 0.05: sigma_w 0.003 (limit 0.015) resolves it, sigma_w 0.0195 (limit
  // 0.0975) does not; the severity is reported in both, flagged in the second. Bias: sigma
  // 1e-5 m, limit 5e-5 <= 2e-4 m. The residual is always resolved.
  ReducedModelParams m;
  Detector det(GatedThresholds(), PersistenceTwo());
  const WindowDiagnosis strong = det.Step(m, Window(0.9, 0.02, 0.0));
  EXPECT_TRUE(strong.severity_resolved[kModeWindingShort]);
  EXPECT_TRUE(strong.severity_resolved[kModeDemagnetization]);
  EXPECT_TRUE(strong.severity_resolved[kModePositionSensor]);
  EXPECT_TRUE(strong.severity_resolved[kModeUnknown]);
  const WindowDiagnosis weak = det.Step(m, WeakWindow(0.9));
  EXPECT_NEAR(weak.severity[kModeWindingShort], 0.3, 1e-12);
  EXPECT_FALSE(weak.severity_resolved[kModeWindingShort]);
  EXPECT_FALSE(weak.severity_resolved[kModeDemagnetization]);
  EXPECT_TRUE(weak.severity_resolved[kModeBearingWear]);  // sigma_f 0.001 / 3.5: resolved
  const WindowDiagnosis none = det.Step(m, Window(NAN, NAN, 0.0, false));
  EXPECT_FALSE(none.severity_resolved[kModeWindingShort]);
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

// detection.friction_change_ratio (off in the bundled config, docs/diagnosis.md §11 seventh
// round, part 5): after 8 windows with friction sigma 0.001 / 3.5, two windows with kappa 0.97
// (d_w 0.09 > h) and a friction sigma 2.5 times the median (a friction step inside them) defer
// their winding exceedance; the next window with an ordinary sigma that also exceeds confirms,
// credited with the deferred evidence. Without the rule the second window confirms. A window
// whose kappa is back to 1 drops the credit (a friction step, not a short).
TEST(Detection, AFrictionChangeInsideTheWindowDefersTheWindingDecision) {
  ReducedModelParams m;
  Thresholds th;
  th.h = {0.05, 0.01, 2e-4, 0.005, 3.0};
  DetectionOptions o = PersistenceTwo();
  o.friction_change_ratio = 2.0;
  auto inflated = [](double kappa) {
    WindowEstimate e = Window(kappa, 0.02, 0.0);
    e.sigma[kCoulomb] = 0.0025;
    return e;
  };
  for (const bool rule : {false, true}) {
    Detector det(th, rule ? o : PersistenceTwo());
    for (int k = 0; k < 8; ++k) EXPECT_FALSE(det.Step(m, Window(1.0, 0.02, 0.0)).alarm[kIndWinding]);
    EXPECT_FALSE(det.Step(m, inflated(0.97)).alarm[kIndWinding]);
    EXPECT_EQ(det.Step(m, inflated(0.97)).alarm[kIndWinding], !rule) << rule;
    EXPECT_TRUE(det.Step(m, Window(0.97, 0.02, 0.0)).alarm[kIndWinding]) << rule;
  }
  Detector step(th, o);
  for (int k = 0; k < 8; ++k) (void)step.Step(m, Window(1.0, 0.02, 0.0));
  (void)step.Step(m, inflated(0.97));
  (void)step.Step(m, inflated(0.97));
  EXPECT_FALSE(step.Step(m, Window(1.0, 0.02, 0.0)).alarm[kIndWinding]);
  EXPECT_FALSE(step.Step(m, Window(1.0, 0.02, 0.0)).alarm[kIndWinding]);
  DetectionOptions bad = o;
  bad.friction_change_ratio = 0.5;
  EXPECT_FALSE(bad.IsValid(nullptr));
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

// Phase currents of a sinusoidal drive at constant electrical frequency f_e whose current-vector
// magnitude carries the modulation 1 + sum_p beta_p (w_p - 1/3) (w_p = cos^2(theta_e - 2 pi p / 3)
// / 1.5, the shares of the unmodulated set, which a common scale leaves unchanged), plus white
// current noise. The local mean over one electrical period is then 1 (mean share 1/3), so
// q = sum_p beta_p (w_p - 1/3) and the regression must return the centred beta.
SampleData ModulatedCurrents(const std::array<double, 3>& beta, double noise, uint64_t seed) {
  SampleData d;
  const double dt = 1e-3, fe = 37.0, amplitude = 3.0;
  const int pole_pairs = 4;
  RandomStream rng(seed, "test.phase_current.noise");
  for (int k = 0; k < 4000; ++k) {
    const double t = k * dt, the = 2.0 * std::numbers::pi * fe * t;
    std::array<double, 3> c{};
    double m = 1.0;
    for (int p = 0; p < 3; ++p) {
      c[p] = std::cos(the - 2.0 * std::numbers::pi * p / 3.0);
      m += beta[p] * (c[p] * c[p] / 1.5 - 1.0 / 3.0);
    }
    d.t.push_back(t);
    d.theta.push_back(the / pole_pairs);
    d.limited.push_back(0);
    for (int p = 0; p < 3; ++p) {
      d.phase_current[p].push_back(amplitude * m * c[p] + noise * rng.Normal());
    }
  }
  return d;
}

PhaseAsymmetry AsymmetryOf(const SampleData& d, std::size_t first_bin = 0) {
  PhaseAsymmetryOptions o;
  const std::vector<PhaseBinStats> bins = PhaseAsymmetryBins(d, 10, 4, o);
  EXPECT_EQ(bins.size(), 400u);
  return EstimatePhaseAsymmetry(bins.data() + first_bin, 100, o);  // a 1 s window of 10 ms bins
}

TEST(PhaseAsymmetry, RecoversAKnownModulationAndNamesTheShortedPhase) {
  // beta = (0.05, 0.15, -0.20) (centred): phase c lowest, so the shorted phase is a (c precedes a
  // in a -> b -> c -> a); a = 0.20.
  const PhaseAsymmetry a = AsymmetryOf(ModulatedCurrents({0.05, 0.15, -0.20}, 0.01, 1), 50);
  ASSERT_TRUE(a.valid);
  EXPECT_NEAR(a.coefficient[0], 0.05, 0.01);
  EXPECT_NEAR(a.coefficient[1], 0.15, 0.01);
  EXPECT_NEAR(a.coefficient[2], -0.20, 0.01);
  EXPECT_NEAR(a.coefficient[0] + a.coefficient[1] + a.coefficient[2], 0.0, 1e-12);
  EXPECT_EQ(a.lowest_phase, 2);
  EXPECT_NEAR(a.statistic, 0.20, 0.01);
  EXPECT_GT(a.statistic_sigma, 0.0);
  EXPECT_LT(a.statistic_sigma, 0.01);
  EXPECT_GT(a.samples, 900);  // all but the two ends' half period
}

TEST(PhaseAsymmetry, SymmetricCurrentsGiveZeroWithinTheirSigma) {
  // Noise 0.03 A on 3 A: the coefficients scatter about 0 and the sigma covers the scatter (the
  // normalised errors of 20 independent windows have an RMS near 1).
  double ss = 0.0;
  int n = 0;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const PhaseAsymmetry a = AsymmetryOf(ModulatedCurrents({0.0, 0.0, 0.0}, 0.03, seed));
    ASSERT_TRUE(a.valid);
    for (int p = 0; p < 3; ++p) {
      EXPECT_LT(std::abs(a.coefficient[p]), 0.005);
      ss += (a.coefficient[p] / a.sigma[p]) * (a.coefficient[p] / a.sigma[p]);
      ++n;
    }
  }
  const double rms_z = std::sqrt(ss / n);
  EXPECT_GT(rms_z, 0.6);
  EXPECT_LT(rms_z, 1.5);
}

// Symmetric currents that run into the drive's current limit (|i| 1.8 times the running level,
// flagged limited) for the first 1.5 rad of every third electrical period, always at the same
// angle, as the acceleration of a repeated move does at the same rotor position. The limited
// samples themselves are skipped, but a sample whose period holds some of them sees a mean M_k
// that is too high, so q is biased there, and the bias depends on the angle: it correlates with
// the shares. Skipping those periods (the default) removes that spurious asymmetry; counting
// them reads the symmetric unit above the floor of h_a, as a short.
TEST(PhaseAsymmetry, APeriodWithACurrentLimitedSampleIsSkipped) {
  const double kClipEnd = 1.5, kClipScale = 1.8;
  SampleData d = ModulatedCurrents({0.0, 0.0, 0.0}, 0.01, 3);
  int clipped = 0;
  for (std::size_t k = 0; k < d.t.size(); ++k) {
    const double the = d.theta[k] * 4.0, turns = std::floor(the / (2.0 * std::numbers::pi));
    if (static_cast<int>(turns) % 3 == 0 && the - 2.0 * std::numbers::pi * turns < kClipEnd) {
      for (auto& c : d.phase_current) c[k] *= kClipScale;
      d.limited[k] = 1;
      ++clipped;
    }
  }
  ASSERT_GT(clipped, 300);
  PhaseAsymmetryOptions skip, keep;
  keep.skip_limited_periods = false;
  const auto bins_skip = PhaseAsymmetryBins(d, 10, 4, skip);
  const auto bins_keep = PhaseAsymmetryBins(d, 10, 4, keep);
  const PhaseAsymmetry a = EstimatePhaseAsymmetry(bins_skip.data(), 100, skip);
  const PhaseAsymmetry b = EstimatePhaseAsymmetry(bins_keep.data(), 100, keep);
  ASSERT_TRUE(a.valid);
  ASSERT_TRUE(b.valid);
  for (int p = 0; p < 3; ++p) EXPECT_LT(std::abs(a.coefficient[p]), 0.005) << p;
  EXPECT_GT(b.statistic, 0.02);  // above the floor of h_a: it would name a short
  EXPECT_LT(a.samples, b.samples);
}

TEST(PhaseAsymmetry, NotAvailableWithoutPhaseCurrentsOrBelowTheCurrentFloor) {
  SampleData none = ModulatedCurrents({0.0, 0.0, 0.0}, 0.0, 1);
  for (auto& v : none.phase_current) v.clear();
  EXPECT_TRUE(PhaseAsymmetryBins(none, 10, 4, PhaseAsymmetryOptions{}).empty());
  PhaseAsymmetryOptions high;
  high.min_current = 10.0;  // |i| = 3 sqrt(1.5) = 3.67 A
  const SampleData d = ModulatedCurrents({0.05, 0.15, -0.20}, 0.01, 1);
  const std::vector<PhaseBinStats> bins = PhaseAsymmetryBins(d, 10, 4, high);
  EXPECT_FALSE(EstimatePhaseAsymmetry(bins.data(), 100, high).valid);
}

TEST(PhaseAsymmetry, AccumulatesOverlappingWindowsByInformation) {
  // Two windows, sigma 0.004 and 0.002 on every phase: weights 1/16e-6 and 1/4e-6 (1 : 4), so
  // beta = (1 * 0.1 + 4 * 0.2) / 5 = 0.18 on phase a; with overlap r = 4 (1 s windows every
  // 0.25 s) sigma = sqrt(4 / (62500 + 250000)) = 0.003578.
  AsymmetryAccumulator acc(4.0);
  PhaseAsymmetry w;
  w.valid = true;
  w.coefficient = {0.1, 0.0, -0.1};
  w.sigma = {0.004, 0.004, 0.004};
  acc.Add(w);
  w.coefficient = {0.2, -0.1, -0.1};
  w.sigma = {0.002, 0.002, 0.002};
  acc.Add(w);
  acc.Add(PhaseAsymmetry{});  // invalid: ignored
  const PhaseAsymmetry m = acc.Mean();
  EXPECT_EQ(acc.windows(), 2);
  EXPECT_NEAR(m.coefficient[0], 0.18, 1e-12);
  EXPECT_NEAR(m.coefficient[2], -0.1, 1e-12);
  EXPECT_NEAR(m.sigma[0], std::sqrt(4.0 / 312500.0), 1e-12);
  EXPECT_EQ(m.lowest_phase, 2);
  EXPECT_NEAR(m.statistic, 0.1, 1e-12);
  // Threshold: max(0.01, 1.25 (0.004 + 4.69 * 0.001)) = 0.0108625.
  PhaseAsymmetry healthy = m;
  healthy.statistic = 0.004;
  healthy.statistic_sigma = 0.001;
  EXPECT_NEAR(SetAsymmetryThreshold(healthy, 100, 4.69, 1.25, 0.01).h, 0.0108625, 1e-12);
  EXPECT_DOUBLE_EQ(SetAsymmetryThreshold(healthy, 100, 4.69, 1.25, 0.02).h, 0.02);
  EXPECT_EQ(SetAsymmetryThreshold(PhaseAsymmetry{}, 0, 4.69, 1.25, 0.02).h, 0.0);
}

TEST(PhaseAsymmetry, IsolatorSeparatesShortDemagnetisationAndNotIdentifiable) {
  AsymmetryThreshold th;
  th.h = 0.02;
  th.z = 4.69;
  WindowDiagnosis alarm;
  alarm.mode_active[kModeWindingShort] = true;
  alarm.mode_mask = 1 << kModeWindingShort;
  PhaseAsymmetry asym;
  asym.valid = true;
  asym.coefficient = {0.05, 0.15, -0.20};
  asym.sigma = {0.004, 0.004, 0.004};
  asym.statistic = 0.20;
  asym.statistic_sigma = 0.004;
  asym.lowest_phase = 2;
  PhaseAsymmetry sym = asym;
  sym.coefficient = {0.001, 0.002, -0.003};
  sym.sigma = {0.001, 0.001, 0.001};
  sym.statistic = 0.003;
  sym.statistic_sigma = 0.001;
  PhaseAsymmetry vague = sym;
  vague.sigma = {0.01, 0.01, 0.01};
  // A short: after `persistence` (2) windows a = 0.2 > h and > z sigma (4.69 * 0.00566): the
  // shorted phase is a (c, the lowest, precedes a).
  WindingIsolator shorted(th, 2, 4.0);
  WindowDiagnosis d = alarm;
  shorted.Apply(asym, &d);
  EXPECT_EQ(d.shorted_phase, -1);
  d = alarm;
  shorted.Apply(asym, &d);
  EXPECT_EQ(d.shorted_phase, 0);
  EXPECT_TRUE(d.mode_active[kModeWindingShort]);
  // Demagnetisation: a + z sigma = 0.003 + 4.69 * 0.00141 = 0.0096 < h.
  WindingIsolator demag(th, 2, 4.0);
  d = alarm;
  demag.Apply(sym, &d);
  EXPECT_TRUE(d.mode_active[kModeWindingShort]);
  d = alarm;
  demag.Apply(sym, &d);
  EXPECT_FALSE(d.mode_active[kModeWindingShort]);
  EXPECT_TRUE(d.mode_active[kModeDemagnetization]);
  EXPECT_EQ(d.mode_mask, 1 << kModeDemagnetization);
  // Not enough information (after 4 windows sigma 0.01, a + z sigma = 0.05 > h, a < h): stays
  // winding_short without a phase.
  WindingIsolator unknown(th, 2, 4.0);
  for (int k = 0; k < 4; ++k) {
    d = alarm;
    unknown.Apply(vague, &d);
    EXPECT_TRUE(d.mode_active[kModeWindingShort]);
    EXPECT_FALSE(d.mode_active[kModeDemagnetization]);
    EXPECT_EQ(d.shorted_phase, -1);
  }
  // The same with group_undecided: from the second window (persistence 2) the undecided episode,
  // whose a = 0.003 is below h, is the group {winding_short, demagnetization}.
  WindingIsolator grouped(th, 2, 4.0, 0.8, true);
  for (int k = 0; k < 4; ++k) {
    d = alarm;
    grouped.Apply(vague, &d);
    EXPECT_TRUE(d.mode_active[kModeWindingShort]);
    EXPECT_EQ(d.mode_active[kModeDemagnetization], k >= 1) << k;
    EXPECT_EQ(d.mode_mask, k >= 1 ? (1 << kModeWindingShort) | (1 << kModeDemagnetization)
                                  : 1 << kModeWindingShort);
  }
  // An undecided episode whose estimate is above h (a = 0.03 > h, but a < z sigma = 0.0469)
  // stays winding_short even with group_undecided.
  PhaseAsymmetry leaning = vague;
  leaning.coefficient = {0.015, 0.015, -0.03};
  leaning.statistic = 0.03;
  leaning.lowest_phase = 2;
  WindingIsolator leaning_short(th, 2, 4.0, 0.8, true);
  for (int k = 0; k < 3; ++k) {
    d = alarm;
    leaning_short.Apply(leaning, &d);
    EXPECT_TRUE(d.mode_active[kModeWindingShort]);
    EXPECT_FALSE(d.mode_active[kModeDemagnetization]);
  }
  // The episode ends with the alarm: the accumulation restarts.
  WindowDiagnosis quiet;
  demag.Apply(sym, &quiet);
  EXPECT_FALSE(quiet.mode_active[kModeDemagnetization]);
  d = alarm;
  demag.Apply(asym, &d);
  EXPECT_TRUE(d.mode_active[kModeWindingShort]);
  EXPECT_EQ(d.shorted_phase, -1);
  // Windows that disagree on the lowest phase (c, then b): asymmetric (a_e = 0.025 > h and >
  // z sigma_e = 0.0175), so winding_short, but 1 of 2 votes < phase_agreement 0.8: no phase.
  WindingIsolator mixed(th, 2, 4.0, 0.8);
  PhaseAsymmetry rotated = asym;
  rotated.coefficient = {0.05, -0.20, 0.15};
  rotated.lowest_phase = 1;
  d = alarm;
  mixed.Apply(asym, &d);
  d = alarm;
  mixed.Apply(rotated, &d);
  EXPECT_TRUE(d.mode_active[kModeWindingShort]);
  EXPECT_EQ(d.shorted_phase, -1);
  // Uncalibrated (h = 0): nothing changes.
  WindingIsolator off(AsymmetryThreshold{}, 2, 4.0);
  for (int k = 0; k < 3; ++k) {
    d = alarm;
    off.Apply(sym, &d);
    EXPECT_TRUE(d.mode_active[kModeWindingShort]);
  }
}

}  // namespace
}  // namespace emaphm::diagnosis
