#include "emaphm/degradation/wear.h"

#include <gtest/gtest.h>

#include <cmath>

namespace emaphm::degradation {
namespace {

// Hand-worked Archard: k = 1e-8, rho = 0.3, H = 7e9 Pa, F = 2000 N at v = 0.05 m/s (100 W):
//   a = 1e-8 x 0.3 x 100 / 7e9 = 4.285714e-17 m^3/s; after 1000 h (3.6e6 s):
//   pure Archard  V = 1.542857e-10 m^3, severity c V = 1e8 V = 0.01542857;
//   feedback x_c = 0.05 (V_c = 5e-10 m^3): V = V_c (exp(a t / V_c) - 1)
//     = 5e-10 (exp(0.3085714) - 1) = 5e-10 x 0.3614786 = 1.807393e-10 m^3, severity 0.01807393.
constexpr double kPower = 2000.0 * 0.05;
constexpr double kHours1000 = 3.6e6;

TEST(Wear, ArchardVolumeRateAndPureArchardLife) {
  WearParams p = BearingWearDefaults();
  EXPECT_NEAR(WearVolumeRate(p, kPower, 1.0), 4.285714e-17, 1e-22);
  EXPECT_NEAR(WearVolumeRate(p, -kPower, 2.0), 2 * 4.285714e-17, 1e-22);  // sign ignored
  p.feedback_severity = 0.0;
  const double v = AdvanceWear(p, 0.0, kPower, 1.0, kHours1000);
  EXPECT_NEAR(v, 1.542857e-10, 1e-15);
  EXPECT_NEAR(WearSeverity(p, v), 0.01542857, 1e-7);
  // Linear in the work: twice the time, twice the wear.
  EXPECT_NEAR(AdvanceWear(p, v, kPower, 1.0, kHours1000), 2 * v, 1e-20);
}

TEST(Wear, FeedbackClosedForm) {
  const WearParams p = BearingWearDefaults();
  const double v = AdvanceWear(p, 0.0, kPower, 1.0, kHours1000);
  EXPECT_NEAR(v, 1.807393e-10, 1e-15);
  EXPECT_NEAR(WearSeverity(p, v), 0.01807393, 1e-7);
  // Many small steps give the same volume (the step is exact).
  double w = 0.0;
  for (int i = 0; i < 3600; ++i) w = AdvanceWear(p, w, kPower, 1.0, 1000.0);
  EXPECT_NEAR(w / v, 1.0, 1e-12);
}

TEST(Wear, OdeFormAgreesWithExactStep) {
  const WearParams p = BearingWearDefaults();
  double v = 0.0;
  const double h = kHours1000 / 2000.0;
  for (int i = 0; i < 2000; ++i) {
    const double k1 = WearDerivative(p, v, kPower, 1.0);
    const double k2 = WearDerivative(p, v + 0.5 * h * k1, kPower, 1.0);
    const double k3 = WearDerivative(p, v + 0.5 * h * k2, kPower, 1.0);
    const double k4 = WearDerivative(p, v + h * k3, kPower, 1.0);
    v += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_NEAR(v / 1.807393e-10, 1.0, 1e-6);
}

// From new to severity 0.1 with feedback: t = V_c / a ln((V_th + V_c) / V_c)
//   = 5e-10 / 4.285714e-17 x ln(1.5e-9 / 5e-10) = 1.166667e7 x ln 3 = 1.281714e7 s (3560.3 h);
// pure Archard: V_th / a = 1e-9 / 4.285714e-17 = 2.333333e7 s.
TEST(Wear, TimeToSeverityIsTheInverseOfTheStep) {
  WearParams p = BearingWearDefaults();
  const double t = WearTimeToSeverity(p, 0.0, kPower, 1.0, 0.1);
  EXPECT_NEAR(t, 1.281714e7, 10.0);
  EXPECT_NEAR(WearSeverity(p, AdvanceWear(p, 0.0, kPower, 1.0, t)), 0.1, 1e-12);
  EXPECT_EQ(WearTimeToSeverity(p, 2e-9, kPower, 1.0, 0.1), 0.0);
  EXPECT_TRUE(std::isinf(WearTimeToSeverity(p, 0.0, 0.0, 1.0, 0.1)));
  p.feedback_severity = 0.0;
  EXPECT_NEAR(WearTimeToSeverity(p, 0.0, kPower, 1.0, 0.1), 2.333333e7, 10.0);
}

TEST(Wear, ScrewDefaultsFollowTheirDerivation) {
  const WearParams s = ScrewWearDefaults();
  const double pi = 3.14159265358979;
  // rho = 0.05 pi 16 mm / 5 mm = 0.5027; c = 1 / (3 pi 16 mm 0.5 mm sin 45 deg) = 18757 m/m^3.
  EXPECT_NEAR(s.sliding_ratio, 0.05 * pi * 0.016 / 0.005, 0.003);
  EXPECT_NEAR(s.severity_per_volume, 1.0 / (3 * pi * 0.016 * 0.5e-3 * std::sqrt(0.5)), 50.0);
  const WearParams b = BearingWearDefaults();
  EXPECT_NEAR(b.sliding_ratio, 0.02 * 0.012 * 2 * pi / 0.005, 0.002);
  std::string err;
  EXPECT_TRUE(s.IsValid(&err)) << err;
  EXPECT_TRUE(b.IsValid(&err)) << err;
  WearParams bad = b;
  bad.hardness = 0.0;
  EXPECT_FALSE(bad.IsValid(&err));
  EXPECT_NE(err.find("hardness"), std::string::npos);
}

}  // namespace
}  // namespace emaphm::degradation
