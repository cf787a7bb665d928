// Backlash and jam separation (mode_separation.h): the flank play against its closed form on
// hand-built bins, a bias and a gain error giving zero play, the one-sided-load sign rule, the
// jam rule, and the whole pipeline on the synthetic plant with a reversing load.
#include "emaphm/diagnosis/mode_separation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "emaphm/core/error.h"
#include "emaphm/core/random.h"
#include "emaphm/core/yaml.h"
#include "emaphm/diagnosis/config.h"
#include "emaphm/diagnosis/diagnosis.h"
#include "emaphm/diagnosis/synthetic_plant.h"
#include "test_plant.h"

namespace emaphm::diagnosis {
namespace {

ReducedModelParams PositionModel() {
  ReducedModelParams m;
  m.position_scale = 2.6526e-4;
  m.position_offset = 0.05;
  m.compliance = 1.0 / 1.5e8;
  return m;
}

// 100 bins (one window) of a 0.5 Hz, 20 mm motion; the load alternates between +F and -F every
// 25 bins (or stays at +F). x_LVDT = g x_enc + bias - (b/2) sgn F (+ noise).
std::vector<Bin> FlankBins(const ReducedModelParams& m, double play, double bias, double gain,
                           bool reversing, double noise = 0.0, uint64_t seed = 1) {
  RandomStream r(seed, "test.flank");
  std::vector<Bin> bins(100);
  for (std::size_t j = 0; j < bins.size(); ++j) {
    Bin& b = bins[j];
    b.t = 0.01 * static_cast<double>(j);
    const double x = 0.05 + 0.02 * std::sin(std::numbers::pi * b.t);
    b.force = reversing && (j / 25) % 2 == 1 ? -3000.0 : 3000.0;
    b.theta = (x - m.position_offset + m.compliance * b.force) / m.Scale();
    const double x_enc = m.EncoderPosition(b.theta, b.force);
    b.x_meas = gain * x_enc + bias - 0.5 * play * (b.force > 0.0 ? 1.0 : -1.0) + noise * r.Normal();
  }
  return bins;
}

TEST(ModeSeparation, ThePlayEqualsTheFreePlayInserted) {
  const ReducedModelParams m = PositionModel();
  const SeparationOptions o;
  // Exact data: the flank coefficient is the play (closed form), whatever bias rides on it.
  for (double b : {2e-4, 5e-4, 1e-3}) {
    const std::vector<Bin> bins = FlankBins(m, b, 3e-4, 1.0, true);
    const FlankPlay p = EstimateFlankPlay(bins.data(), bins.size(), m, o);
    EXPECT_NEAR(p.play, b, 1e-12) << b;
    // 4 blocks of 25 bins, the 5 bins after each of the 3 flank changes dropped.
    EXPECT_EQ(p.bins_compression + p.bins_tension, 85);
    EXPECT_EQ(p.LoadedFlank(o.min_flank_bins), 0);
  }
  // With 2 um of LVDT noise per bin: within 4 sigma, and sigma of the order of the noise over
  // sqrt of the bins.
  const std::vector<Bin> noisy = FlankBins(m, 5e-4, 0.0, 1.0, true, 2e-6, 7);
  const FlankPlay p = EstimateFlankPlay(noisy.data(), noisy.size(), m, o);
  EXPECT_LT(std::abs(p.play - 5e-4), 4.0 * p.sigma);
  EXPECT_GT(p.sigma, 0.2e-6);
  EXPECT_LT(p.sigma, 2e-6);
}

TEST(ModeSeparation, ABiasOrAGainErrorGivesZeroPlay) {
  const ReducedModelParams m = PositionModel();
  const SeparationOptions o;
  const std::vector<Bin> bias = FlankBins(m, 0.0, 1e-3, 1.0, true);
  EXPECT_NEAR(EstimateFlankPlay(bias.data(), bias.size(), m, o).play, 0.0, 1e-12);
  const std::vector<Bin> gain = FlankBins(m, 0.0, 0.0, 1.01, true);
  EXPECT_NEAR(EstimateFlankPlay(gain.data(), gain.size(), m, o).play, 0.0, 1e-12);
}

TEST(ModeSeparation, AOneSidedLoadLeavesThePlayUnobservable) {
  const ReducedModelParams m = PositionModel();
  const SeparationOptions o;
  const std::vector<Bin> bins = FlankBins(m, 5e-4, 0.0, 1.0, false);
  const FlankPlay p = EstimateFlankPlay(bins.data(), bins.size(), m, o);
  EXPECT_TRUE(std::isnan(p.play));
  EXPECT_EQ(p.LoadedFlank(o.min_flank_bins), 1);
  // The window ends with the offset lost motion gives on the compression flank, -b/2.
  EXPECT_NEAR(p.end_offset, -2.5e-4, 1e-12);
}

Thresholds SensorThresholds() {
  Thresholds th;
  th.h = {0.06, 0.015, 2e-4, 0.005, 3.0};
  th.stddev = {0.01, 0.002, 2e-5, 5e-4, 0.3};
  th.z = 4.69;
  th.z_window = {4.69, 4.69, 8.9, 8.5, 0.0};
  return th;
}

WindowDiagnosis SensorAlarm(double bias) {
  WindowDiagnosis d;
  d.indicators.value.fill(0.0);
  d.indicators.sigma.fill(1e-6);
  d.indicators.value[kIndBias] = bias;
  d.alarm[kIndBias] = true;
  d.mode_active[kModePositionSensor] = true;
  return d;
}

TEST(ModeSeparation, AnOffsetOfLostMotionsSignUnderAOneSidedLoadIsTheGroupSensorOrBacklash) {
  SeparationOptions o;
  o.backlash = true;
  FlankPlay one_sided;
  one_sided.bins_compression = 100;
  // Compression: lost motion moves x_LVDT - x_enc by -b/2. A negative offset is either.
  {
    ModeSeparator s(SensorThresholds(), o, DetectionOptions{}, 0.25);
    WindowDiagnosis d = SensorAlarm(-4e-4);
    one_sided.end_offset = -4e-4;
    s.Apply(one_sided, &d);
    // Both named: the bias is still detected, the play sized from the offset, b = 2 |offset|.
    EXPECT_TRUE(d.mode_active[kModePositionSensor]);
    EXPECT_TRUE(d.mode_active[kModeBacklash]);
    EXPECT_FALSE(d.mode_active[kModeUnknown]);
    EXPECT_EQ(d.mode_mask, (1 << kModePositionSensor) | (1 << kModeBacklash));
    EXPECT_DOUBLE_EQ(d.severity[kModeBacklash], 8e-4);
  }
  // A positive one cannot be lost motion on that flank: position_sensor.
  {
    ModeSeparator s(SensorThresholds(), o, DetectionOptions{}, 0.25);
    WindowDiagnosis d = SensorAlarm(4e-4);
    one_sided.end_offset = 4e-4;
    s.Apply(one_sided, &d);
    EXPECT_TRUE(d.mode_active[kModePositionSensor]);
    EXPECT_FALSE(d.mode_active[kModeUnknown]);
    EXPECT_FALSE(d.mode_active[kModeBacklash]);
  }
  // A reversing load that shows no play: a bias, position_sensor whatever its sign.
  {
    ModeSeparator s(SensorThresholds(), o, DetectionOptions{}, 0.25);
    FlankPlay both;
    both.bins_compression = both.bins_tension = 40;
    both.play = 1e-6;
    both.sigma = 1e-6;
    both.end_offset = -4e-4;
    WindowDiagnosis d = SensorAlarm(-4e-4);
    s.Apply(both, &d);
    EXPECT_TRUE(d.mode_active[kModePositionSensor]);
    EXPECT_FALSE(d.mode_active[kModeBacklash]);
  }
}

TEST(ModeSeparation, APlayConfirmedOverPersistenceWindowsIsBacklash) {
  SeparationOptions o;
  o.backlash = true;
  ModeSeparator s(SensorThresholds(), o, DetectionOptions{}, 0.25);
  FlankPlay p;
  p.bins_compression = p.bins_tension = 40;
  p.play = 5e-4;
  p.sigma = 5e-6;
  p.end_offset = -2.5e-4;
  WindowDiagnosis first = SensorAlarm(-2.5e-4);
  s.Apply(p, &first);
  EXPECT_TRUE(first.play_exceed);
  EXPECT_FALSE(first.mode_active[kModeBacklash]);  // persistence 2
  WindowDiagnosis second = SensorAlarm(-2.5e-4);
  s.Apply(p, &second);
  EXPECT_TRUE(second.mode_active[kModeBacklash]);
  EXPECT_FALSE(second.mode_active[kModePositionSensor]);
  EXPECT_DOUBLE_EQ(second.severity[kModeBacklash], 5e-4);
  // A play below the floor (1e-4 m) does not exceed.
  ModeSeparator quiet(SensorThresholds(), o, DetectionOptions{}, 0.25);
  p.play = 5e-5;
  WindowDiagnosis d;
  quiet.Apply(p, &d);
  EXPECT_FALSE(d.play_exceed);
}

WindowDiagnosis FrictionAlarm(double friction, bool winding) {
  WindowDiagnosis d;
  d.indicators.value.fill(0.0);
  d.indicators.sigma.fill(0.001);
  d.indicators.value[kIndFriction] = friction;
  d.alarm[kIndFriction] = true;
  d.mode_active[kModeBearingWear] = true;
  d.severity[kModeBearingWear] = friction;
  if (winding) {
    d.indicators.value[kIndWinding] = 0.3;
    d.alarm[kIndWinding] = true;
    d.mode_active[kModeWindingShort] = true;
  }
  return d;
}

TEST(ModeSeparation, AFrictionBeyondBearingWearIsAJamAndCarriesItsWindingAlarm) {
  SeparationOptions o;
  o.jam = true;
  ModeSeparator s(SensorThresholds(), o, DetectionOptions{}, 0.25);
  WindowDiagnosis wear = FrictionAlarm(0.05, false);
  s.Apply(FlankPlay{}, &wear);
  EXPECT_TRUE(wear.mode_active[kModeBearingWear]);
  EXPECT_FALSE(wear.mode_active[kModeJam]);
  // Beyond jam_friction but within the bearing wear the design model declares (0.3): the
  // group {bearing_wear, jam}, the winding alarm the jam causes not reported.
  {
    ModeSeparator g(SensorThresholds(), o, DetectionOptions{}, 0.25);
    WindowDiagnosis both = FrictionAlarm(0.2, true);
    g.Apply(FlankPlay{}, &both);
    EXPECT_EQ(both.mode_mask, (1 << kModeBearingWear) | (1 << kModeJam));
  }
  // Just above the largest bearing wear: 0.305 - 4.69 sqrt(0.001^2 + 0.002^2) = 0.2945 <= 0.3,
  // the group (the unit's own friction is known to sd 0.002 only); 0.315 gives 0.3045: jam.
  {
    ModeSeparator g(SensorThresholds(), o, DetectionOptions{}, 0.25);
    WindowDiagnosis edge = FrictionAlarm(0.305, false);
    g.Apply(FlankPlay{}, &edge);
    EXPECT_EQ(edge.mode_mask, (1 << kModeBearingWear) | (1 << kModeJam));
    ModeSeparator h(SensorThresholds(), o, DetectionOptions{}, 0.25);
    WindowDiagnosis beyond = FrictionAlarm(0.315, false);
    h.Apply(FlankPlay{}, &beyond);
    EXPECT_EQ(beyond.mode_mask, 1 << kModeJam);
  }
  // With overlap 4 (1 s windows every 0.25 s) the first jam window and the 3 that overlap it
  // (they straddle the step) do not decide jam alone; the 5th does.
  {
    ModeSeparator w(SensorThresholds(), o, DetectionOptions{}, 0.25, 4.0);
    for (int k = 1; k <= 5; ++k) {
      WindowDiagnosis d = FrictionAlarm(0.4, false);
      w.Apply(FlankPlay{}, &d);
      EXPECT_EQ(d.mode_mask, k <= 4 ? (1 << kModeBearingWear) | (1 << kModeJam) : 1 << kModeJam)
          << k;
    }
  }
  WindowDiagnosis jam = FrictionAlarm(0.4, true);
  s.Apply(FlankPlay{}, &jam);
  EXPECT_TRUE(jam.mode_active[kModeJam]);
  EXPECT_FALSE(jam.mode_active[kModeBearingWear]);
  EXPECT_FALSE(jam.mode_active[kModeWindingShort]);
  EXPECT_EQ(jam.mode_mask, 1 << kModeJam);
  // The episode stays a jam while its alarms hold, even through a window reading less.
  WindowDiagnosis later = FrictionAlarm(0.05, true);
  s.Apply(FlankPlay{}, &later);
  EXPECT_EQ(later.mode_mask, 1 << kModeJam);
  // Both alarms clear: the next friction episode starts as bearing wear again.
  WindowDiagnosis cleared;
  s.Apply(FlankPlay{}, &cleared);
  EXPECT_EQ(cleared.mode_mask, 0);
  WindowDiagnosis next = FrictionAlarm(0.05, false);
  s.Apply(FlankPlay{}, &next);
  EXPECT_EQ(next.mode_mask, 1 << kModeBearingWear);
}

// The stall evidence on hand-built bins. Model: k_t 0.5 N m/A, I_max 7 A (capacity 3.5 N m),
// r = 2.6526e-4 m/rad, eta_d 0.855, tau_c 0.02 N m. Of 100 bins, 60 are current-limited with
// |omega| < 5 rad/s under 3 kN: 1 - (r 3000 / 0.855 + 0.02) / 3.5 = 1 - (0.93074 + 0.02) / 3.5
// = 0.72836; 20 more are limited but moving (20 rad/s: a reversal under load, not a stall) and
// 20 valid. Fraction 0.6, excess 0.72836, its spread over the bins 0 (one load).
TEST(ModeSeparation, TheStallEvidenceIsTheUnexplainedShareOfTheTorqueCapacity) {
  ReducedModelParams m = PositionModel();
  m.torque_constant = 0.5;
  m.current_limit = 7.0;
  m.efficiency_drive = 0.855;
  m.coulomb = 0.02;
  std::vector<Bin> bins(100);
  for (std::size_t j = 0; j < bins.size(); ++j) {
    bins[j].force = j % 2 == 0 ? 3000.0 : -3000.0;  // |F| enters: the load's sign is unknown
    bins[j].electrical_valid = j >= 80;
    bins[j].w = j < 60 ? (j % 3 == 0 ? -2.0 : 1.0) : 20.0;
  }
  FlankPlay p;
  EstimateStall(bins.data(), bins.size(), m, SeparationOptions{}, &p);
  EXPECT_DOUBLE_EQ(p.stall_fraction, 0.6);
  EXPECT_NEAR(p.stall_excess, 1.0 - (2.6526e-4 * 3000.0 / 0.855 + 0.02) / 3.5, 1e-12);
  EXPECT_NEAR(p.stall_excess, 0.72836, 1e-5);
  EXPECT_NEAR(p.stall_excess_sigma, 0.0, 1e-7);
  // A load the drive's capacity nearly matches (12 kN: 3.723 N m / 3.5) leaves nothing
  // unexplained: an overload, not a jam.
  for (Bin& b : bins) b.force = 12000.0;
  EstimateStall(bins.data(), bins.size(), m, SeparationOptions{}, &p);
  EXPECT_LT(p.stall_excess, 0.0);
  for (Bin& b : bins) b.electrical_valid = true;  // nothing limited: no stall
  EstimateStall(bins.data(), bins.size(), m, SeparationOptions{}, &p);
  EXPECT_EQ(p.stall_fraction, 0.0);
  EXPECT_TRUE(std::isnan(p.stall_excess));
}

// A stalled jam: no fit (every indicator NaN), the windows' stall evidence only. It confirms
// after `persistence` stall windows, holds through windows whose stall share dips (a command
// reversal) while nothing is identified, reports the episode's largest excess as its severity
// (a bound: sigma 0), and clears after `persistence` windows that identify the friction again.
// An overload (stall share high, excess below jam_friction) raises nothing.
TEST(ModeSeparation, AStallAtTheCurrentLimitThatTheLoadDoesNotExplainIsAJam) {
  SeparationOptions o;
  o.jam = true;
  DetectionOptions det;
  det.persistence = 2;
  ModeSeparator s(SensorThresholds(), o, det, 0.25);
  auto blind = [] {
    WindowDiagnosis d;
    d.indicators.value.fill(std::numeric_limits<double>::quiet_NaN());
    d.indicators.sigma.fill(std::numeric_limits<double>::quiet_NaN());
    d.severity.fill(std::numeric_limits<double>::quiet_NaN());
    return d;
  };
  auto stall = [](double fraction, double excess) {
    FlankPlay p;
    p.stall_fraction = fraction;
    p.stall_excess = excess;
    p.stall_excess_sigma = 0.1;
    return p;
  };
  WindowDiagnosis a = blind();
  s.Apply(stall(0.9, 0.5), &a);
  EXPECT_EQ(a.mode_mask, 0);  // one window: not yet
  WindowDiagnosis b = blind();
  s.Apply(stall(0.95, 0.7), &b);
  EXPECT_EQ(b.mode_mask, 1 << kModeJam);
  EXPECT_DOUBLE_EQ(b.severity[kModeJam], 0.7);
  EXPECT_EQ(b.severity_sigma[kModeJam], 0.0);
  for (int k = 0; k < 3; ++k) {  // the stall share dips at a reversal: the episode holds
    WindowDiagnosis c = blind();
    s.Apply(stall(0.3, 0.6), &c);
    EXPECT_EQ(c.mode_mask, 1 << kModeJam) << k;
    EXPECT_DOUBLE_EQ(c.severity[kModeJam], 0.7) << k;  // the episode's bound
  }
  for (int k = 0; k < 2; ++k) {  // free motion again: identified, no alarm
    WindowDiagnosis f;
    f.indicators.value.fill(0.0);
    f.indicators.sigma.fill(0.001);
    s.Apply(FlankPlay{}, &f);
    EXPECT_EQ(f.mode_mask, k == 0 ? 1 << kModeJam : 0) << k;
  }
  ModeSeparator overload(SensorThresholds(), o, det, 0.25);
  for (int k = 0; k < 4; ++k) {
    WindowDiagnosis d = blind();
    overload.Apply(stall(1.0, 0.05), &d);  // the load explains 95 % of the capacity
    EXPECT_EQ(d.mode_mask, 0) << k;
  }
  o.stall_fraction = 0.0;  // off
  ModeSeparator off(SensorThresholds(), o, det, 0.25);
  for (int k = 0; k < 4; ++k) {
    WindowDiagnosis d = blind();
    off.Apply(stall(1.0, 0.7), &d);
    EXPECT_EQ(d.mode_mask, 0) << k;
  }
}

TEST(ModeSeparation, AWindingAlarmSoonAfterKappaAboveOneIsUnknown) {
  SeparationOptions o;
  o.jam = true;
  ModeSeparator s(SensorThresholds(), o, DetectionOptions{}, 0.25);
  WindowDiagnosis high;
  high.indicators.value.fill(0.0);
  high.indicators.sigma.fill(0.001);
  high.indicators.value[kIndWinding] = -0.12;  // kappa 1.04, resolved (4.69 * 0.001 < 0.06)
  s.Apply(FlankPlay{}, &high);
  EXPECT_EQ(high.mode_mask, 0);
  WindowDiagnosis w = FrictionAlarm(0.0, true);
  w.alarm[kIndFriction] = false;
  w.mode_active[kModeBearingWear] = false;
  s.Apply(FlankPlay{}, &w);
  EXPECT_EQ(w.mode_mask, 1 << kModeUnknown);
  // Without the kappa-high window a winding alarm stays winding_short.
  ModeSeparator plain(SensorThresholds(), o, DetectionOptions{}, 0.25);
  WindowDiagnosis v = FrictionAlarm(0.0, true);
  v.alarm[kIndFriction] = false;
  v.mode_active[kModeBearingWear] = false;
  plain.Apply(FlankPlay{}, &v);
  EXPECT_EQ(v.mode_mask, 1 << kModeWindingShort);
}

TEST(ModeSeparation, ConfigSectionIsCheckedAndOffWhenAbsent) {
  const DiagnosisConfig none = ParseDiagnosisConfig(yaml::Node::LoadString("window: {}\n"), ".");
  EXPECT_FALSE(none.options.separation.backlash);
  EXPECT_FALSE(none.options.separation.jam);
  const DiagnosisConfig c = ParseDiagnosisConfig(
      yaml::Node::LoadString("separation: {backlash: true, jam: true, jam_friction: 0.2}\n"), ".");
  EXPECT_TRUE(c.options.separation.backlash);
  EXPECT_DOUBLE_EQ(c.options.separation.jam_friction, 0.2);
  try {
    (void)ParseDiagnosisConfig(
        yaml::Node::LoadString("separation:\n  jam: true\n  jam_frictin: 0.2\n", "d.yaml"), ".");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("d.yaml:3:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("jam_frictin"), std::string::npos) << e.what();
  }
}

// The pipeline on the synthetic plant: calibrated on healthy runs (one-sided load), then a run
// whose load reverses (+-3 kN) with a fault from 4 s.
class SeparationPipeline : public ::testing::Test {
 protected:
  static SyntheticPlantOptions Plant(uint64_t seed) { return test_support::CalibrationPlant(seed); }
  static void SetUpTestSuite() {
    std::vector<SampleData> runs;
    for (uint64_t seed : {1, 2}) {
      runs.push_back(ExtractSamples(GenerateSyntheticRun(Plant(seed)), SignalNames{}, {}));
    }
    ReducedModelParams initial;
    initial.coulomb = 0.02;
    initial.viscous = 1e-4;
    initial.inertia = 3e-4;
    cal_ = new Calibration();
    ASSERT_TRUE(Calibrate(runs, initial, Options(), cal_).converged());
  }
  static void TearDownTestSuite() { delete cal_; }
  static DiagnosisOptions Options() {
    DiagnosisOptions o;
    o.separation.backlash = o.separation.jam = true;
    return o;
  }
  static SyntheticPlantOptions Reversing(uint64_t seed) {
    SyntheticPlantOptions o = Plant(seed);
    o.duration = 10.0;
    o.load_mean = 0.0;
    o.load_step = 3000.0;
    o.load_frequency = 1.0;  // both flanks loaded in every window
    return o;
  }
  static std::array<int, kNumModes> WindowsPerMode(const SyntheticPlantOptions& p) {
    const DiagnosisResult r =
        Diagnose(ExtractSamples(GenerateSyntheticRun(p), SignalNames{}, {}), *cal_, Options());
    std::array<int, kNumModes> n{};
    for (const WindowRecord& w : r.windows) {
      for (int m = 0; m < kNumModes; ++m) n[m] += w.diagnosis.mode_active[m] ? 1 : 0;
    }
    return n;
  }
  static Calibration* cal_;
};
Calibration* SeparationPipeline::cal_ = nullptr;

TEST_F(SeparationPipeline, BacklashUnderAReversingLoadIsBacklashWithItsPlay) {
  SyntheticPlantOptions p = Reversing(11);
  p.backlash = [](double t) { return t >= 4.0 ? 5e-4 : 0.0; };
  const DiagnosisResult r =
      Diagnose(ExtractSamples(GenerateSyntheticRun(p), SignalNames{}, {}), *cal_, Options());
  int backlash = 0, sensor = 0;
  for (const WindowRecord& w : r.windows) {
    backlash += w.diagnosis.mode_active[kModeBacklash] ? 1 : 0;
    sensor += w.diagnosis.mode_active[kModePositionSensor] ? 1 : 0;
    if (w.estimate.t_start > 4.5 && std::isfinite(w.play.play)) {
      EXPECT_NEAR(w.play.play, 5e-4, 5.0 * w.play.sigma + 5e-6) << w.estimate.t_end;
    }
  }
  EXPECT_GT(backlash, 15);
  EXPECT_EQ(sensor, 0);
}

TEST_F(SeparationPipeline, ABiasUnderAReversingLoadStaysPositionSensor) {
  SyntheticPlantOptions p = Reversing(12);
  p.sensor_bias = [](double t) { return t >= 4.0 ? -5e-4 : 0.0; };
  const std::array<int, kNumModes> n = WindowsPerMode(p);
  EXPECT_GT(n[kModePositionSensor], 15);
  EXPECT_EQ(n[kModeBacklash], 0);
}

TEST_F(SeparationPipeline, AFrictionBeyondBearingWearIsAJam) {
  SyntheticPlantOptions p = Plant(13);
  p.duration = 10.0;
  // Beyond the largest bearing wear the design model declares (0.3 of capacity): jam alone,
  // once the windows start after the end of the first jam window (before: the group, in the
  // 4 windows that overlap that one).
  p.friction_fraction = [](double t) { return t >= 4.0 ? 0.5 : 0.0; };
  const std::array<int, kNumModes> jam = WindowsPerMode(p);
  EXPECT_GT(jam[kModeJam], 15);
  EXPECT_LE(jam[kModeBearingWear], 4);
  // Beyond jam_friction (0.12) but a wear a bearing can reach: the group, in the same windows.
  p.friction_fraction = [](double t) { return t >= 4.0 ? 0.2 : 0.0; };
  const std::array<int, kNumModes> group = WindowsPerMode(p);
  EXPECT_GT(group[kModeJam], 15);
  EXPECT_EQ(group[kModeBearingWear], group[kModeJam]);
  p.friction_fraction = [](double t) { return t >= 4.0 ? 0.05 : 0.0; };
  const std::array<int, kNumModes> wear = WindowsPerMode(p);
  EXPECT_GT(wear[kModeBearingWear], 15);
  EXPECT_EQ(wear[kModeJam], 0);
}

}  // namespace
}  // namespace emaphm::diagnosis
