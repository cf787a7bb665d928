// Criticality analysis against a MIL-STD-1629A worksheet worked by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "emaphm/design/analyses.h"
#include "test_util.h"

namespace emaphm::design {
namespace {

using testing::FromYaml;
using testing::ModeIndex;

// Two items, t = 5 h operating time.
//   pump:  lambda_p = 20 per 1e6 h, three modes
//     A: alpha 0.5, beta 1.0, severity II
//     B: alpha 0.3, beta 0.5, severity II
//     C: alpha 0.2, beta 0.1, severity III
//   valve: lambda_p = 2 per 1e6 h
//     D: alpha 0.9, beta 1.0, severity I
//     E: alpha 0.1, beta 1.0, severity IV
constexpr const char* kWorksheet = R"(
analysis:
  criticality: {operating_time_h: 5}
blocks:
  - {id: pump, lru: true}
  - {id: valve, lru: true}
failure_modes:
  - {id: A, block: pump, severity: 2, rate: 20, mode_ratio: 0.5, effect_probability: 1.0, symptoms: [s]}
  - {id: B, block: pump, severity: 2, rate: 20, mode_ratio: 0.3, effect_probability: 0.5, symptoms: [s]}
  - {id: C, block: pump, severity: 3, rate: 20, mode_ratio: 0.2, effect_probability: 0.1, symptoms: [s]}
  - {id: D, block: valve, severity: 1, rate: 2, mode_ratio: 0.9, effect_probability: 1.0, symptoms: [s]}
  - {id: E, block: valve, severity: 4, rate: 2, mode_ratio: 0.1, effect_probability: 1.0, symptoms: [s]}
symptoms:
  - {id: s}
)";

TEST(Criticality, Mil1629aWorksheetNumbers) {
  const CompiledModel m = FromYaml(kWorksheet);
  CriticalityOptions o = CriticalityOptions::FromModel(m.model.settings);
  ASSERT_EQ(o.operating_time_h, 5.0);
  const CriticalityResult r = AnalyzeCriticality(m, o);
  const int32_t a = ModeIndex(m, "A"), b = ModeIndex(m, "B"), c = ModeIndex(m, "C"),
                d = ModeIndex(m, "D"), e = ModeIndex(m, "E");
  // Cm = beta * alpha * lambda_p * t  (lambda_p per 1e6 h, so Cm is per 1e6 operations of t):
  //   A: 1.0 * 0.5 * 20 * 5 = 50       B: 0.5 * 0.3 * 20 * 5 = 15     C: 0.1 * 0.2 * 20 * 5 = 2
  //   D: 1.0 * 0.9 *  2 * 5 =  9       E: 1.0 * 0.1 *  2 * 5 = 1
  EXPECT_NEAR(r.modes[a].cm, 50.0, 1e-9);
  EXPECT_NEAR(r.modes[b].cm, 15.0, 1e-9);
  EXPECT_NEAR(r.modes[c].cm, 2.0, 1e-9);
  EXPECT_NEAR(r.modes[d].cm, 9.0, 1e-9);
  EXPECT_NEAR(r.modes[e].cm, 1.0, 1e-9);
  // Mode rates alpha * lambda_p: 10, 6, 4, 1.8, 0.2 per 1e6 h.
  EXPECT_NEAR(r.modes[a].mode_rate, 10.0, 1e-9);
  EXPECT_NEAR(r.modes[e].mode_rate, 0.2, 1e-9);
  // P = 1 - exp(-alpha lambda t): A: 1 - exp(-5e-5).
  EXPECT_NEAR(r.modes[a].probability, -std::expm1(-5e-5), 1e-15);
  // Item criticality Cr = sum of Cm per severity class: pump II = 50 + 15 = 65, pump III = 2;
  // valve I = 9, valve IV = 1.
  const int32_t pump = 0, valve = 1;
  ASSERT_EQ(m.model.blocks[pump].id, "pump");
  EXPECT_NEAR(r.item[pump][1], 65.0, 1e-9);
  EXPECT_NEAR(r.item[pump][2], 2.0, 1e-9);
  EXPECT_NEAR(r.item[pump][0], 0.0, 1e-12);
  EXPECT_NEAR(r.item[valve][0], 9.0, 1e-9);
  EXPECT_NEAR(r.item[valve][3], 1.0, 1e-9);
}

TEST(Criticality, RateLimitLevelsAndDefaultRiskMatrix) {
  const CompiledModel m = FromYaml(kWorksheet);
  const CriticalityResult r =
      AnalyzeCriticality(m, CriticalityOptions::FromModel(m.model.settings));
  // Default limits A >= 100, B >= 10, C >= 1, D >= 0.1: rates 10 -> B, 6 -> C, 4 -> C,
  // 1.8 -> C, 0.2 -> D.
  auto level = [&](const char* id) { return r.levels[r.modes[ModeIndex(m, id)].level].name; };
  EXPECT_EQ(level("A"), "B");
  EXPECT_EQ(level("B"), "C");
  EXPECT_EQ(level("C"), "C");
  EXPECT_EQ(level("D"), "C");
  EXPECT_EQ(level("E"), "D");
  // Default matrix: (II,B) high, (II,C) high, (III,C) medium, (I,C) high, (IV,D) low.
  auto region = [&](const char* id) { return r.modes[ModeIndex(m, id)].region; };
  EXPECT_EQ(region("A"), RiskRegion::kHigh);
  EXPECT_EQ(region("B"), RiskRegion::kHigh);
  EXPECT_EQ(region("C"), RiskRegion::kMedium);
  EXPECT_EQ(region("D"), RiskRegion::kHigh);
  EXPECT_EQ(region("E"), RiskRegion::kLow);
  // High-risk list ordered by decreasing Cm: A (50), B (15), D (9).
  ASSERT_EQ(r.high_risk.size(), 3u);
  EXPECT_EQ(m.node_id(r.high_risk[0]), "A");
  EXPECT_EQ(m.node_id(r.high_risk[1]), "B");
  EXPECT_EQ(m.node_id(r.high_risk[2]), "D");
  // Matrix cells: (II, C) holds B only; (II, B) holds A.
  ASSERT_EQ(r.cells[1][2].size(), 1u);
  EXPECT_EQ(m.node_id(r.cells[1][2][0]), "B");
  ASSERT_EQ(r.cells[1][1].size(), 1u);
  EXPECT_EQ(m.node_id(r.cells[1][1][0]), "A");
}

TEST(Criticality, Mil1629aShareLevels) {
  const CompiledModel m = FromYaml(kWorksheet);
  CriticalityOptions o = CriticalityOptions::FromModel(m.model.settings);
  o.method = OccurrenceMethod::kMil1629a;
  const CriticalityResult r = AnalyzeCriticality(m, o);
  // Share of the overall failure probability in t: P_i / P_total with P_total =
  // 1 - exp(-sum alpha lambda t) = 1 - exp(-1.1e-4). For rare events the share is close to the
  // rate share 10/22, 6/22, 4/22, 1.8/22, 0.2/22 = 0.4545, 0.2727, 0.1818, 0.0818, 0.00909:
  // levels A (> 0.20), A, B (0.10-0.20), C (0.01-0.10), D (0.001-0.01).
  const double p_total = -std::expm1(-22.0 * 1e-6 * 5.0);
  const int32_t a = ModeIndex(m, "A");
  EXPECT_NEAR(r.modes[a].share, -std::expm1(-10e-6 * 5.0) / p_total, 1e-12);
  EXPECT_NEAR(r.modes[a].share, 10.0 / 22.0, 1e-4);
  auto level = [&](const char* id) { return r.levels[r.modes[ModeIndex(m, id)].level].name; };
  EXPECT_EQ(level("A"), "A");
  EXPECT_EQ(level("B"), "A");
  EXPECT_EQ(level("C"), "B");
  EXPECT_EQ(level("D"), "C");
  EXPECT_EQ(level("E"), "D");
  // (III, B) is medium in the default matrix, (IV, D) low, (I, C) high.
  EXPECT_EQ(r.modes[ModeIndex(m, "C")].region, RiskRegion::kMedium);
  EXPECT_EQ(r.modes[ModeIndex(m, "D")].region, RiskRegion::kHigh);
}

TEST(Criticality, WeibullModeUsesCumulativeHazard) {
  // Weibull shape 2, scale 1000 h, alpha 1, beta 0.5, t = 5 h:
  //   H(5) = (5 / 1000)^2 = 2.5e-5  ->  Cm = beta * 1e6 * H = 12.5
  // Equivalent rate for the occurrence level with T = 10,000 h:
  //   1e6 * H(T) / T = 1e6 * (10000/1000)^2 / 10000 = 1e4 per 1e6 h  -> level A.
  const CompiledModel m = FromYaml(R"(
analysis: {criticality: {operating_time_h: 5, reference_time_h: 10000}}
blocks: [{id: b}]
failure_modes:
  - {id: w, block: b, severity: 3, weibull: {shape: 2, scale_h: 1000}, effect_probability: 0.5,
     symptoms: [s]}
symptoms: [{id: s}]
)");
  const CriticalityResult r =
      AnalyzeCriticality(m, CriticalityOptions::FromModel(m.model.settings));
  EXPECT_NEAR(r.modes[0].hazard, 2.5e-5, 1e-18);
  EXPECT_NEAR(r.modes[0].cm, 12.5, 1e-9);
  EXPECT_NEAR(r.modes[0].mode_rate, 1e4, 1e-6);
  EXPECT_EQ(r.levels[r.modes[0].level].name, "A");
}

TEST(Criticality, UserLevelsAndRiskMatrix) {
  const CompiledModel m = FromYaml(R"(
analysis:
  criticality:
    occurrence:
      levels: [{name: hi, min: 5}, {name: lo, min: 0}]
    risk_matrix: {1: [high, high], 2: [high, medium], 3: [medium, low], 4: [low, low]}
blocks: [{id: b}]
failure_modes:
  - {id: x, block: b, severity: 2, rate: 6, symptoms: [s]}
  - {id: y, block: b, severity: 2, rate: 4, symptoms: [s]}
symptoms: [{id: s}]
)");
  const CriticalityResult r =
      AnalyzeCriticality(m, CriticalityOptions::FromModel(m.model.settings));
  // x: rate 6 >= 5 -> "hi" -> (2, hi) high; y: 4 < 5 -> "lo" -> (2, lo) medium.
  EXPECT_EQ(r.levels[r.modes[ModeIndex(m, "x")].level].name, "hi");
  EXPECT_EQ(r.modes[ModeIndex(m, "x")].region, RiskRegion::kHigh);
  EXPECT_EQ(r.modes[ModeIndex(m, "y")].region, RiskRegion::kMedium);
}

TEST(Criticality, OptionsValidation) {
  std::string error;
  CriticalityOptions o;
  EXPECT_TRUE(o.IsValid(&error));
  o.operating_time_h = 0;
  EXPECT_FALSE(o.IsValid(&error));
  o.operating_time_h = 1;
  o.levels = {{"A", "", 1.0}, {"B", "", 2.0}};
  EXPECT_FALSE(o.IsValid(&error));
  o.levels = {{"A", "", 1.0}, {"B", "", 0.0}};
  EXPECT_TRUE(o.IsValid(&error)) << error;
  o.risk = DefaultRiskMatrix(5);  // 5 columns for 2 levels
  EXPECT_FALSE(o.IsValid(&error));
}

}  // namespace
}  // namespace emaphm::design
