#include "emaphm/degradation/progression.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "emaphm/degradation/parameter_table.h"

namespace emaphm::degradation {
namespace {

TEST(Progression, EnumTableAndTargets) {
  for (const auto& e : EnumNames(Mechanism{})) {
    EXPECT_EQ(ParseEnumName<Mechanism>(e.name), e.value);
    EXPECT_STRNE(EnumName(e.value), "?");
  }
  EXPECT_STREQ(FaultTarget(Mechanism::kInsulation), "test.motor.phase_a.turns_fraction");
  EXPECT_STREQ(FaultTarget(Mechanism::kBearingWear), "test.bearing.friction");
  EXPECT_STREQ(FaultTarget(Mechanism::kScrewWear), "test.screw.backlash");
  EXPECT_STREQ(SeverityUnit(Mechanism::kScrewWear), "m");
  EXPECT_EQ(NumRateParameters(DefaultProgression(Mechanism::kInsulation)), 2);
  EXPECT_EQ(NumRateParameters(DefaultProgression(Mechanism::kScrewWear)), 1);
  EXPECT_EQ(DefaultProgression(Mechanism::kScrewWear).wear.severity_per_volume,
            ScrewWearDefaults().severity_per_volume);
}

// Mix: 30 % at 438.15 K, 2 kN at 0.05 m/s; 70 % at 428.15 K, 1 kN at -0.02 m/s.
//   mean AF = 0.3 x 2 + 0.7 x 1 = 1.3;  mean |F v| = 0.3 x 100 + 0.7 x 20 = 44 W.
TEST(Progression, MeanStressIsTheTimeWeightedMean) {
  const ProgressionModel m = DefaultProgression(Mechanism::kInsulation);
  Usage u;
  u.segments = {{"hot", 0.3, {438.15, 2000.0, 0.05}}, {"cool", 0.7, {428.15, 1000.0, -0.02}}};
  std::string err;
  ASSERT_TRUE(u.IsValid(&err)) << err;
  const Stress s = MeanStress(m, u);
  EXPECT_NEAR(s.thermal_acceleration, 1.3, 1e-12);
  EXPECT_NEAR(s.ram_power, 44.0, 1e-12);
  u.segments[0].fraction = 0.4;
  EXPECT_FALSE(u.IsValid(&err));
  EXPECT_NE(err.find("sum to 1"), std::string::npos);
}

TEST(Progression, AdvanceAndTimeToSeverityDispatchToTheLaws) {
  for (Mechanism mech : {Mechanism::kInsulation, Mechanism::kBearingWear, Mechanism::kScrewWear}) {
    ProgressionModel m = DefaultProgression(mech);
    m.insulation.reference_life = 1000.0;
    const Stress stress{3.0, 150.0};
    const double scales[2] = {1.3, 0.7};
    const double threshold = mech == Mechanism::kScrewWear ? 100e-6 : 0.2;
    const ProgressionState s0;
    const double t = TimeToSeverity(m, stress, s0, scales, threshold);
    ASSERT_TRUE(std::isfinite(t)) << EnumName(mech);
    ProgressionState s = s0;
    Advance(m, stress, t, scales, &s);
    EXPECT_NEAR(Severity(m, s) / threshold, 1.0, 1e-10) << EnumName(mech);
    // Halfway the severity is below the threshold.
    ProgressionState h = s0;
    Advance(m, stress, 0.5 * t, scales, &h);
    EXPECT_LT(Severity(m, h), threshold);
    // The state round-trips through its severity.
    const ProgressionState back = StateFromSeverity(m, Severity(m, s), s.x[0]);
    EXPECT_NEAR(Severity(m, back), Severity(m, s), 1e-15);
  }
}

TEST(Progression, FaultTargetValues) {
  const ProgressionModel ins = DefaultProgression(Mechanism::kInsulation);
  EXPECT_DOUBLE_EQ(FaultTargetValue(ins, StateFromSeverity(ins, 0.25)), 0.75);
  const ProgressionModel bw = DefaultProgression(Mechanism::kBearingWear);
  EXPECT_DOUBLE_EQ(FaultTargetValue(bw, StateFromSeverity(bw, 0.04)), 0.04);
  EXPECT_DOUBLE_EQ(RateScatter(ins, 1), ins.insulation.growth_scatter);
  EXPECT_DOUBLE_EQ(RateScatter(bw, 0), bw.wear.coefficient_scatter);
}

}  // namespace
}  // namespace emaphm::degradation

namespace emaphm::degradation {
namespace {

// Every parameter of the structs is in its table exactly once (a new field without a table
// entry would be unreadable from files): the table's members cover sizeof(Params) / 8 doubles.
TEST(ParameterTable, CoversEveryField) {
  EXPECT_EQ(InsulationParameterTable().size() * sizeof(double), sizeof(InsulationParams));
  EXPECT_EQ(WearParameterTable().size() * sizeof(double), sizeof(WearParams));
  InsulationParams p;
  for (const auto& e : InsulationParameterTable()) p.*e.member = -1.0;
  for (const auto& e : InsulationParameterTable()) EXPECT_EQ(p.*e.member, -1.0) << e.name;
  EXPECT_EQ(p.reference_life, -1.0);
  EXPECT_EQ(p.rate_volatility, -1.0);
  WearParams w;
  for (const auto& e : WearParameterTable()) w.*e.member = -2.0;
  EXPECT_EQ(w.hardness, -2.0);
  EXPECT_EQ(w.feedback_severity, -2.0);
}

}  // namespace
}  // namespace emaphm::degradation
