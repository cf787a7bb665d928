// The tracked severity (severity_tracker.h): the filter against its closed forms (the
// precision-weighted mean of a constant severity, the overlap inflation, the random walk's
// growth over windows without an estimate), the restart at a step, the filter's own variance
// against the scatter of its estimate over seeds on a random-walk truth, and the config section.
#include "emaphm/diagnosis/severity_tracker.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "emaphm/core/error.h"
#include "emaphm/core/random.h"
#include "emaphm/core/yaml.h"
#include "emaphm/diagnosis/config.h"

namespace emaphm::diagnosis {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

SeverityTrackingOptions WindingOnly(double q) {
  SeverityTrackingOptions o;
  o.enabled = true;
  o.rate_sigma[kModeWindingShort] = q;
  return o;
}

WindowDiagnosis Window(double y, double sigma) {
  WindowDiagnosis d;
  d.severity.fill(kNan);
  d.severity_sigma.fill(kNan);
  d.severity[kModeWindingShort] = y;
  d.severity_sigma[kModeWindingShort] = sigma;
  d.severity[kModeBearingWear] = 0.5 * y;
  d.severity_sigma[kModeBearingWear] = sigma;
  return d;
}

TEST(SeverityTracker, AConstantSeverityIsThePrecisionWeightedMeanOfTheWindows) {
  // q = 0, no overlap: after windows y_i with sigma_i the filter holds sum(y/s^2) / sum(1/s^2)
  // with variance 1 / sum(1/s^2) (hand-worked: 0.20/0.01^2, 0.26/0.02^2, 0.21/0.01^2 ->
  // (2000 + 650 + 2100) / (10000 + 2500 + 10000) = 0.211111, sigma = 1/sqrt(22500) = 0.0066667).
  SeverityTracker t(WindingOnly(1e-12), 0.25, 1.0);
  const double y[] = {0.20, 0.26, 0.21}, s[] = {0.01, 0.02, 0.01};
  WindowDiagnosis d;
  for (int i = 0; i < 3; ++i) {
    d = Window(y[i], s[i]);
    t.Apply(&d);
  }
  EXPECT_NEAR(d.severity_tracked[kModeWindingShort], 4750.0 / 22500.0, 1e-12);
  EXPECT_NEAR(d.severity_tracked_sigma[kModeWindingShort], 1.0 / 150.0, 1e-12);
  // An untracked mode reports its window's severity.
  EXPECT_EQ(d.severity_tracked[kModeBearingWear], d.severity[kModeBearingWear]);
  EXPECT_EQ(d.severity_tracked_sigma[kModeBearingWear], d.severity_sigma[kModeBearingWear]);
}

TEST(SeverityTracker, OverlappingWindowsCountAsTheIndependentDataTheyHold) {
  // Windows of length 4 steps: each later window's variance is inflated by 4, so N windows of
  // sigma s leave P = 1 / (1/s^2 + (N - 1) / (4 s^2)); N = 9: s^2 / 3.
  SeverityTracker t(WindingOnly(1e-12), 0.25, 4.0);
  WindowDiagnosis d;
  for (int i = 0; i < 9; ++i) {
    d = Window(0.3, 0.02);
    t.Apply(&d);
  }
  EXPECT_NEAR(d.severity_tracked_sigma[kModeWindingShort], 0.02 / std::sqrt(3.0), 1e-12);
  EXPECT_NEAR(d.severity_tracked[kModeWindingShort], 0.3, 1e-15);
}

TEST(SeverityTracker, WindowsWithoutAnEstimateOnlyLetTheSeverityDrift) {
  // q = 0.02 / sqrt(s), step 0.25 s: each window without an estimate adds q^2 dt = 1e-4 to P.
  SeverityTracker t(WindingOnly(0.02), 0.25, 1.0);
  WindowDiagnosis d = Window(0.25, 0.01);
  t.Apply(&d);
  for (int i = 0; i < 3; ++i) {
    d = Window(kNan, kNan);
    t.Apply(&d);
  }
  EXPECT_NEAR(d.severity_tracked[kModeWindingShort], 0.25, 1e-15);
  EXPECT_NEAR(d.severity_tracked_sigma[kModeWindingShort], std::sqrt(1e-4 + 3e-4), 1e-12);
}

TEST(SeverityTracker, AStepBeyondTheGateRestartsTheTrackAtTheNewWindow) {
  SeverityTrackingOptions o = WindingOnly(0.01);
  SeverityTracker t(o, 0.25, 4.0);
  WindowDiagnosis d;
  for (int i = 0; i < 20; ++i) {
    d = Window(0.0, 0.01);
    t.Apply(&d);
  }
  d = Window(0.30, 0.015);  // the onset: far outside 3 sqrt(P + 4 s^2)
  t.Apply(&d);
  EXPECT_EQ(d.severity_tracked[kModeWindingShort], 0.30);
  EXPECT_EQ(d.severity_tracked_sigma[kModeWindingShort], 0.015);
  // With reset_after = 2 the first outlying window is held out, the second (same side) restarts.
  o.reset_after = 2;
  SeverityTracker t2(o, 0.25, 4.0);
  for (int i = 0; i < 20; ++i) {
    d = Window(0.0, 0.01);
    t2.Apply(&d);
  }
  d = Window(0.30, 0.015);
  t2.Apply(&d);
  EXPECT_NEAR(d.severity_tracked[kModeWindingShort], 0.0, 1e-15);
  d = Window(0.31, 0.015);
  t2.Apply(&d);
  EXPECT_EQ(d.severity_tracked[kModeWindingShort], 0.31);
}

TEST(SeverityTracker, ItsSigmaIsTheScatterOfItsEstimateOnARandomWalk) {
  // Truth d_k = d_{k-1} + N(0, q^2 dt), windows y_k = d_k + N(0, s^2), no overlap, a gate wide
  // enough never to restart: a Kalman filter's P is the variance of its error. Over 400 seeds
  // the mean of (x - d)^2 / P at the 60th window is 1 within its sampling error (chi^2 with 400
  // degrees of freedom: sd 0.071).
  SeverityTrackingOptions o = WindingOnly(0.02);
  o.gate = 1e6;
  double sum = 0.0;
  const int n_seeds = 400;
  for (int seed = 0; seed < n_seeds; ++seed) {
    RandomStream rng(static_cast<uint64_t>(seed), "tracker-test");
    SeverityTracker t(o, 0.25, 1.0);
    double truth = 0.2;
    WindowDiagnosis d;
    for (int k = 0; k < 60; ++k) {
      if (k > 0) truth += rng.Normal(0.0, 0.02 * 0.5);  // q sqrt(dt) = 0.02 * 0.5
      const double s = 0.01 + 0.02 * (k % 3);            // uneven windows, as at varying load
      d = Window(truth + rng.Normal(0.0, s), s);
      t.Apply(&d);
    }
    const double e = d.severity_tracked[kModeWindingShort] - truth;
    const double p = d.severity_tracked_sigma[kModeWindingShort];
    sum += e * e / (p * p);
  }
  EXPECT_NEAR(sum / n_seeds, 1.0, 0.25);
}

TEST(SeverityTracker, OffTheTrackedSeverityIsTheWindows) {
  SeverityTrackingOptions o = WindingOnly(0.01);
  o.enabled = false;
  SeverityTracker t(o, 0.25, 4.0);
  WindowDiagnosis d = Window(0.1, 0.01);
  t.Apply(&d);
  d = Window(0.2, 0.01);
  t.Apply(&d);
  EXPECT_EQ(d.severity_tracked[kModeWindingShort], 0.2);
  EXPECT_EQ(d.severity_tracked_sigma[kModeWindingShort], 0.01);
}

TEST(SeverityTracker, ConfigSectionIsCheckedAndOffWhenAbsent) {
  const DiagnosisConfig none = ParseDiagnosisConfig(yaml::Node::LoadString("window: {}\n"), ".");
  EXPECT_FALSE(none.options.severity_tracking.enabled);
  const DiagnosisConfig c = ParseDiagnosisConfig(
      yaml::Node::LoadString("severity_tracking:\n  enabled: true\n  gate: 4\n"
                             "  rate_sigma: {winding_short: 0.01, position_sensor: 5.0e-5}\n"),
      ".");
  EXPECT_TRUE(c.options.severity_tracking.enabled);
  EXPECT_DOUBLE_EQ(c.options.severity_tracking.gate, 4.0);
  EXPECT_DOUBLE_EQ(c.options.severity_tracking.rate_sigma[kModePositionSensor], 5e-5);
  EXPECT_DOUBLE_EQ(c.options.severity_tracking.rate_sigma[kModeBearingWear], 0.0);
  try {
    (void)ParseDiagnosisConfig(
        yaml::Node::LoadString("severity_tracking:\n  rate_sigma: {winding_shrt: 0.01}\n", "t.yaml"),
        ".");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("t.yaml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("winding_shrt"), std::string::npos) << e.what();
  }
  try {
    (void)ParseDiagnosisConfig(
        yaml::Node::LoadString("severity_tracking:\n  gate: -1\n", "t.yaml"), ".");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("gate"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace emaphm::diagnosis
