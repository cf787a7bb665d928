// The on-board monitor (onboard_monitor.h) on data of the reduced model's own equations: its
// recursive estimate is RecursiveEstimator's on the samples after the homing span with the
// run-start x_0 (reuse, not a copy), checks run every bin_samples * step_bins samples, a winding
// short is isolated with its severity 3 (1 - kappa), a healthy run raises nothing, and a step
// allocates no memory.
#include "emaphm/diagnosis/onboard_monitor.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "counting_new.h"
#include "emaphm/diagnosis/synthetic_plant.h"

namespace emaphm::diagnosis {
namespace {

OnboardModel TestModel(const ReducedModelParams& model) {
  OnboardModel m;
  m.model = model;
  m.scales.torque = 0.01;
  m.scales.power = 3.0;
  m.scales.position = 1e-5;
  // Thresholds on the deviation from a zero healthy mean, healthy spread 1/4 of h.
  m.thresholds.h = {0.05, 0.01, 2e-4, 0.005, 50.0};
  m.thresholds.mean.fill(0.0);
  for (int i = 0; i < kNumIndicators; ++i) m.thresholds.stddev[i] = 0.25 * m.thresholds.h[i];
  m.detection.persistence = 2;
  return m;  // 1 kHz: 10-sample bins, a check every 25 bins, 4 checks per residual window
}

TEST(OnboardMonitor, RecursiveStateIsTheEstimatorsAfterHoming) {
  SyntheticPlantOptions o;
  o.duration = 4.0;
  o.sensor_bias = [](double) { return 0.001; };
  const TimeSeries ts = GenerateSyntheticRun(o);
  const SampleData d = ExtractSamples(ts, SignalNames{}, ExtractOptions{});
  const OnboardModel m = TestModel(o.model);
  OnboardMonitor mon(m);
  ReducedModelParams homed = o.model;
  homed.position_offset = RunStartPositionOffset(d, o.model, m.homing_time);
  RecursiveEstimator rls(homed, m.scales, m.recursive);
  std::size_t k_rls = 0, home = 0;
  for (std::size_t k = 0; k < d.size(); ++k) {
    const MonitorOutput& out = mon.Step(MonitorSampleAt(ts, SignalNames{}, k));
    if (d.t[k] <= d.t[0] + m.homing_time) {
      ++home;
      continue;
    }
    // The estimator sees the same samples, renumbered from the end of homing.
    rls.Update(d, k);  // k - 1 is the previous sample for both
    ++k_rls;
    for (int i = 0; i < kRlsNumParams; ++i) {
      ASSERT_EQ(out.theta[i], rls.theta()[i]) << "sample " << k << " parameter " << i;
      ASSERT_EQ(out.sigma[i], rls.Sigma(i));
    }
  }
  EXPECT_EQ(home, 1001u);  // t in [0, 1] s at 1 kHz
  EXPECT_EQ(k_rls, d.size() - 1001);
}

TEST(OnboardMonitor, ChecksEveryStepAndIsolatesAWindingShort) {
  SyntheticPlantOptions o;
  o.duration = 14.0;
  o.kappa = [](double t) { return t < 7.0 ? 1.0 : 0.9; };  // 1 - n = 3 (1 - kappa) = 0.3
  const TimeSeries ts = GenerateSyntheticRun(o);
  OnboardMonitor mon(TestModel(o.model));
  std::size_t checks = 0, first_check = 0;
  double detected_at = -1.0;
  for (std::size_t k = 0; k < ts.size(); ++k) {
    const MonitorOutput& out = mon.Step(MonitorSampleAt(ts, SignalNames{}, k));
    if (!out.updated) continue;
    if (checks++ == 0) first_check = k;
    if (out.isolated_mode == kModeWindingShort && detected_at < 0) detected_at = ts.time()[k];
    if (ts.time()[k] < 1.0 + 4.0) {  // homing, then 2 forgetting times of settling
      EXPECT_TRUE(std::isnan(out.diagnosis.indicators.value[kIndWinding]));
      EXPECT_TRUE(std::isnan(out.diagnosis.indicators.value[kIndResidual]));
    }
    if (ts.time()[k] < 7.0) {
      EXPECT_EQ(out.diagnosis.mode_mask, 0) << "false alarm at t = " << ts.time()[k];
    }
  }
  // Homing ends after sample 1000; the first check closes 250 samples later.
  EXPECT_EQ(first_check, 1000u + 250u);
  EXPECT_EQ(checks, (ts.size() - 1001) / 250);
  // Detected within two forgetting times of the onset (plus persistence), not before it.
  EXPECT_GT(detected_at, 7.0);
  EXPECT_LT(detected_at, 11.0);
  const MonitorOutput& end = mon.output();
  EXPECT_EQ(end.isolated_mode, kModeWindingShort);
  const double sev = end.diagnosis.severity[kModeWindingShort];
  const double sig = end.diagnosis.severity_sigma[kModeWindingShort];
  EXPECT_GT(sig, 0.0);
  EXPECT_NEAR(sev, 0.3, std::max(3.0 * sig, 0.02));
  EXPECT_GT(end.diagnosis.confidence[kModeWindingShort], 0.99);
}

// A stalled jam on board (OnboardModel::separation.stall_fraction, ModeSeparator's rule): from 6 s the
// motor and the ram stand still, the drive is at its limit and the load is 2 kN. The last
// window's bins are all stalled from 7 s on; two such checks confirm `jam` by 7.5 s, with the
// severity 1 - (r 2000 / eta_d + tau_c) / (k_t I_max) (the load cell's noise averages out to
// within 0.005). Nothing before the stall; with the rule off, no jam.
TEST(OnboardMonitor, AStallAtTheCurrentLimitIsAJam) {
  SyntheticPlantOptions o;
  o.duration = 10.0;
  const TimeSeries plant = GenerateSyntheticRun(o);
  const SignalNames n;
  std::size_t k6 = 0;
  while (plant.time()[k6] < 6.0) ++k6;
  TimeSeries ts;
  ts.time() = plant.time();
  for (const Channel& c : plant.channels()) {
    std::vector<double> v = c.values;
    for (std::size_t k = k6; k < v.size(); ++k) {
      if (c.name == n.motor_angle || c.name == n.ram_position) v[k] = v[k6];
      if (c.name == n.current_limited) v[k] = 1.0;
      if (c.name == n.load_force) v[k] = 2000.0;
    }
    ts.Add(c.name, c.unit, c.description, std::move(v));
  }
  const auto& t = ts.time();
  const ReducedModelParams& pm = o.model;
  const double expected =
      1.0 - (pm.Scale() * 2000.0 / pm.efficiency_drive + pm.coulomb) /
                (pm.torque_constant * pm.current_limit);
  for (const bool on : {false, true}) {
    OnboardModel m = TestModel(o.model);
    if (on) {
      m.separation.stall_fraction = 0.5;
      m.stall_residual_checks = 0;
    }
    OnboardMonitor mon(m);
    double first_jam = -1.0;
    for (std::size_t k = 0; k < ts.size(); ++k) {
      const MonitorOutput& out = mon.Step(MonitorSampleAt(ts, n, k));
      if (!out.updated) continue;
      if (out.diagnosis.mode_active[kModeJam] && first_jam < 0.0) first_jam = t[k];
      if (t[k] < 6.0) {
        EXPECT_FALSE(out.diagnosis.mode_active[kModeJam]) << t[k];
      }
    }
    if (!on) {
      EXPECT_LT(first_jam, 0.0);
      continue;
    }
    EXPECT_GT(first_jam, 6.5);
    EXPECT_LE(first_jam, 7.5 + 1e-9);
    const MonitorOutput& end = mon.output();
    EXPECT_EQ(end.isolated_mode, kModeJam);
    EXPECT_NEAR(end.diagnosis.severity[kModeJam], expected, 1e-9);
    EXPECT_EQ(end.diagnosis.severity_sigma[kModeJam], 0.0);
    EXPECT_FALSE(end.diagnosis.mode_active[kModeWindingShort]);
  }
}

TEST(OnboardMonitor, StepAllocatesNothingAndSkipsNonFiniteSamples) {
  SyntheticPlantOptions o;
  o.duration = 3.0;
  const TimeSeries ts = GenerateSyntheticRun(o);
  OnboardMonitor mon(TestModel(o.model));
  std::vector<MonitorSample> samples;
  for (std::size_t k = 0; k < ts.size(); ++k) samples.push_back(MonitorSampleAt(ts, SignalNames{}, k));
  samples[1500].bus_current = std::nan("");
  const long before = test::g_allocations.load();
  for (const MonitorSample& s : samples) (void)mon.Step(s);
  EXPECT_EQ(test::g_allocations.load(), before);
  EXPECT_EQ(mon.skipped(), 1u);
  EXPECT_GT(mon.output().checks, 0u);
}

TEST(OnboardMonitor, ConfigWithoutRecursiveFormIsRefused) {
  DiagnosisConfig cfg;
  cfg.options.run_recursive = false;
  try {
    (void)MakeOnboardModel(cfg, Calibration{}, 1000.0);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "recursive.enabled");
  }
  cfg.options.run_recursive = true;
  cfg.options.window.step = 0.3;  // 100 bins is not a whole number of 30-bin steps
  try {
    (void)MakeOnboardModel(cfg, Calibration{}, 1000.0);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key(), "window.step");
  }
  const OnboardModel m = MakeOnboardModel(DiagnosisConfig{}, Calibration{}, 2000.0);
  EXPECT_EQ(m.bin_samples, 20);  // 0.01 s bins at 2 kHz
  EXPECT_EQ(m.step_bins, 25);
  EXPECT_EQ(m.window_blocks, 4);
}

}  // namespace
}  // namespace emaphm::diagnosis
