// The kinematic offset x_0 belongs to the run (issue 18): the motor angle counts from zero at
// power-up, so x = s theta + x_0 with x_0 the ram position at the start. Synthetic runs
// (synthetic_plant.h) with the angle re-zeroed at the first sample, as an incremental encoder
// gives it, started at 0.05 m (calibration) and 0.03 m (diagnosis): referenced at the run
// start, the 0.02 m difference is no bias; referenced at calibration it is a -20 mm "bias" (the
// tour's false detection). A 1 mm bias appearing later is still measured.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "emaphm/diagnosis/diagnosis.h"
#include "emaphm/diagnosis/evaluation.h"
#include "emaphm/diagnosis/synthetic_plant.h"

namespace emaphm::diagnosis {
namespace {

constexpr double kPi = std::numbers::pi;

SyntheticPlantOptions Plant(uint64_t seed, double x_mid) {
  SyntheticPlantOptions o;
  o.duration = 8.0;
  o.seed = seed;
  o.x_mid = x_mid;
  o.amplitude = 0.02;
  o.encoder_counts = 16384;
  return o;
}

// The run as an incremental encoder sees it: angle 0 at the first sample; the commutation
// alignment (angle_offset) absorbs the shift of the electrical angle, as a drive's does.
SampleData Incremental(TimeSeries ts, ExtractOptions* eo, int pole_pairs) {
  Channel* a = ts.Find("test.sensor.motor_angle");
  const double theta0 = a->values.front();
  for (double& v : a->values) v -= theta0;
  eo->angle_offset = std::remainder(pole_pairs * theta0, 2.0 * kPi);
  return ExtractSamples(ts, SignalNames{}, *eo);
}

struct TestSetup {
  DiagnosisOptions options;
  Calibration cal;
};

TestSetup CalibratedOn(PositionReference reference) {
  TestSetup s;
  s.options.extract.position_reference = reference;
  std::vector<SampleData> runs;
  for (uint64_t seed : {1, 2}) {
    ExtractOptions eo = s.options.extract;
    runs.push_back(Incremental(GenerateSyntheticRun(Plant(seed, 0.05)), &eo, 4));
    s.options.extract.angle_offset = eo.angle_offset;
  }
  const CalibrationSummary summary = Calibrate(runs, ReducedModelParams{}, s.options, &s.cal);
  EXPECT_TRUE(summary.converged()) << summary.BriefReport();
  return s;
}

double MaxAbsBias(const DiagnosisResult& r) {
  double m = 0.0;
  for (const auto& w : r.windows) {
    const double b = w.diagnosis.indicators.value[kIndBias];
    if (std::isfinite(b)) m = std::max(m, std::abs(b));
  }
  return m;
}

TEST(PositionReference, RunStartOffsetIsTheMeanOfMeasuredMinusEncoderPosition) {
  SampleData d;
  ReducedModelParams m;
  const double s = m.Scale();
  for (int k = 0; k < 5; ++k) {
    d.t.push_back(0.5 * k);
    d.theta.push_back(10.0 * k);
    d.x_meas.push_back(0.02 + s * 10.0 * k + (k % 2 ? 1e-4 : -1e-4));  // noise +-0.1 mm
  }
  // Samples within 1 s of the first: t = 0, 0.5, 1.0 -> (-1e-4 + 1e-4 - 1e-4) / 3.
  EXPECT_NEAR(RunStartPositionOffset(d, m, 1.0), 0.02 - 1e-4 / 3.0, 1e-12);
  ExtractOptions eo;
  eo.position_reference = PositionReference::kCalibration;
  m.position_offset = 0.05;
  EXPECT_EQ(ReferencedModel(d, m, eo).position_offset, 0.05);
}

TEST(PositionReference, AnotherStartPositionIsNoBias) {
  const TestSetup s = CalibratedOn(PositionReference::kRunStart);
  ExtractOptions eo = s.options.extract;
  const SampleData run = Incremental(GenerateSyntheticRun(Plant(3, 0.03)), &eo, 4);
  DiagnosisOptions o = s.options;
  o.extract = eo;
  const DiagnosisResult r = Diagnose(run, s.cal, o);
  EXPECT_LT(MaxAbsBias(r), 1e-4);  // 0.1 mm, against a 20 mm start-position difference
  for (const auto& e : r.events) EXPECT_NE(e.mode, kModePositionSensor);
}

TEST(PositionReference, CalibrationReferenceSeesTheStartDifferenceAsBias) {
  const TestSetup s = CalibratedOn(PositionReference::kCalibration);
  ExtractOptions eo = s.options.extract;
  const SampleData run = Incremental(GenerateSyntheticRun(Plant(3, 0.03)), &eo, 4);
  DiagnosisOptions o = s.options;
  o.extract = eo;
  const DiagnosisResult r = Diagnose(run, s.cal, o);
  EXPECT_NEAR(MaxAbsBias(r), 0.02, 5e-4);  // x_0 of 0.05 m applied to a run started at 0.03 m
}

TEST(PositionReference, ABiasAppearingLaterIsMeasured) {
  const TestSetup s = CalibratedOn(PositionReference::kRunStart);
  SyntheticPlantOptions p = Plant(4, 0.03);
  p.sensor_bias = [](double t) { return t >= 4.0 ? 1e-3 : 0.0; };
  const TimeSeries ts = GenerateSyntheticRun(p);
  ExtractOptions eo = s.options.extract;
  const SampleData run = Incremental(ts, &eo, 4);
  DiagnosisOptions o = s.options;
  o.extract = eo;
  const DiagnosisResult r = Diagnose(run, s.cal, o);
  bool detected = false;
  for (const auto& e : r.events)
    detected |= e.mode == kModePositionSensor && e.confirmed_time > 4.0;
  EXPECT_TRUE(detected);
  EXPECT_NEAR(MaxAbsBias(r), 1e-3, 1e-4);
  // ActiveFaults sees the truth channel from 4 s.
  const auto active = ActiveFaults(ts);
  ASSERT_EQ(active.size(), 1u);
  EXPECT_EQ(active[0].channel, "fault.test.sensor.ram_position.bias");
  EXPECT_NEAR(active[0].first_time, 4.0, 1e-3);
}

}  // namespace
}  // namespace emaphm::diagnosis
