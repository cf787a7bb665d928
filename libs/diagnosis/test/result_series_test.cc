// The per-window output's channel names and the diagnosis's name tables: every estimated
// quantity is a "diag.estimate.*" channel with its unit and meaning, every enum spelling exists
// once (printing and parsing from the same table), and the spellings are the file formats'.
#include <gtest/gtest.h>

#include <string>

#include "emaphm/core/yaml.h"
#include "emaphm/diagnosis/config.h"
#include "emaphm/diagnosis/diagnosis.h"

namespace emaphm::diagnosis {
namespace {

template <typename E>
void ExpectRoundTrip() {
  for (const auto& e : EnumNames(E{})) EXPECT_EQ(ParseEnumName<E>(e.name), e.value) << e.name;
}

TEST(Names, EveryTableRoundTripsAndCoversItsEnum) {
  ExpectRoundTrip<CurrentMethod>();
  ExpectRoundTrip<LossKind>();
  ExpectRoundTrip<CalibrationStatus>();
  ExpectRoundTrip<Indicator>();
  ExpectRoundTrip<Mode>();
  static_assert(EnumNames(Indicator{}).size() == kNumIndicators);
  static_assert(EnumNames(Mode{}).size() == kNumModes);
  const char* const indicators[] = {"winding", "friction", "bias", "gain", "residual"};
  for (int i = 0; i < kNumIndicators; ++i) EXPECT_STREQ(IndicatorName(i), indicators[i]);
  const char* const modes[] = {"winding_short", "bearing_wear", "position_sensor", "unknown",
                               "demagnetization", "backlash", "jam"};
  for (int m = 0; m < kNumModes; ++m) EXPECT_STREQ(ModeName(m), modes[m]);
}

TEST(Names, ConfigParsesEnumsFromTheSharedTables) {
  const auto root = yaml::Node::LoadString(
      "input: {current_method: command_sign, back_emf: sinusoidal}\nestimator: {loss: cauchy}\n",
      "d.yaml");
  const DiagnosisConfig c = ParseDiagnosisConfig(root, ".");
  EXPECT_EQ(c.options.extract.current_method, CurrentMethod::kCommandSign);
  EXPECT_EQ(c.options.extract.back_emf, BackEmfShape::kSinusoidal);
  EXPECT_EQ(c.options.estimator.loss, LossKind::kCauchy);
  try {
    (void)ParseDiagnosisConfig(yaml::Node::LoadString("estimator: {loss: hubr}\n", "d.yaml"), ".");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "d.yaml:1:19: 'estimator.loss': unknown value 'hubr' (expected one of: none, "
                 "huber, cauchy); did you mean 'huber'?");
  }
  const auto solver = yaml::Node::LoadString("calibration_solver: {max_iterations: 7}\n");
  EXPECT_EQ(ParseDiagnosisConfig(solver, ".").options.calibration.max_iterations, 7);
}

TEST(ResultToTimeSeries, EstimatesAreNamedChannelsWithUnitsAndMeaning) {
  DiagnosisResult r;
  WindowRecord w;
  w.estimate.t_end = 1.5;
  for (int p = 0; p < kNumParams; ++p) w.estimate.value[p] = 0.1 * (p + 1);
  r.windows.push_back(w);
  const TimeSeries ts = ResultToTimeSeries(r);
  ASSERT_EQ(ts.size(), 1u);
  EXPECT_EQ(ts.time()[0], 1.5);
  for (int p = 0; p < kNumParams; ++p) {
    const std::string name = ParamName(p);
    EXPECT_EQ(name.rfind("diag.estimate.", 0), 0u) << name;
    const Channel* c = ts.Find(name);
    ASSERT_NE(c, nullptr) << name;
    EXPECT_EQ(c->unit, ParamUnit(p));
    EXPECT_EQ(c->description, std::string("window estimate of the ") + ParamDescription(p));
    EXPECT_EQ(c->values[0], 0.1 * (p + 1));
    ASSERT_NE(ts.Find(name + ".sigma"), nullptr);
  }
  EXPECT_STREQ(ParamName(kKappa), "diag.estimate.kappa");
  EXPECT_STREQ(ParamUnit(kInertia), "kg*m^2");
  EXPECT_NE(ts.Find("diag.indicator.winding"), nullptr);
  EXPECT_NE(ts.Find("diag.severity.bearing_wear.sigma"), nullptr);
}

}  // namespace
}  // namespace emaphm::diagnosis
