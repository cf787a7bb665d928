// Measured figures back into the FMECA: a hand-worked model whose declared detection
// probabilities are replaced by measured ones, the declared-vs-measured comparison and its
// flags, and the trade objective's false-alarm penalty.
#include "emaphm/design/measured.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "emaphm/design/analyses.h"
#include "test_util.h"

namespace emaphm::design {
namespace {

using testing::FromYaml;

// mA -> s1, mB -> s2; a1 sees s1 (pd 0.9, pfa 0.01), a2 sees s1 and s2 (pd 0.5, pfa 0.02).
// Algorithms only (no sensor tests): signatures mA {a1, a2}, mB {a2}.
// Declared P_mA = 1 - (1 - 0.9)(1 - 0.5) = 0.95, P_mB = 0.5.
constexpr const char* kModel = R"(
blocks: [{id: B, lru: true}]
failure_modes:
  - {id: mA, block: B, severity: 2, rate: 1, symptoms: [s1]}
  - {id: mB, block: B, severity: 2, rate: 1, symptoms: [s2]}
symptoms: [{id: s1}, {id: s2}]
sensors: [{id: t1, observes: [s1, s2], baseline: true}]
algorithms:
  - {id: a1, type: diagnostic, sensors: [t1], detects: [s1], detection_probability: 0.9,
     false_alarm_probability: 0.01}
  - {id: a2, type: diagnostic, sensors: [t1], detects: [s1, s2], detection_probability: 0.5,
     false_alarm_probability: 0.02}
)";

// Measured: mA 0.4 in [0.2, 0.6] (declared 0.95 outside), mB 0.5 in [0.3, 0.7] (inside);
// a1 measured 0.4; healthy 0.1 false alarms per hour.
constexpr const char* kSummary = R"({"kind": "emaphm.campaign_summary",
 "failure_modes": {
   "mA": {"runs_scored": 10, "detection_probability": 0.4, "detection_interval": [0.2, 0.6]},
   "mB": {"runs_scored": 10, "detection_probability": 0.5, "detection_interval": [0.3, 0.7]}},
 "algorithms": {
   "a1": {"runs_scored": 10, "detection_probability": 0.4, "detection_interval": [0.2, 0.6]}},
 "healthy": {"hours": 10, "false_alarm_rate_per_h": 0.1,
             "false_alarm_rate_upper_95_per_h": 0.47}})";

std::string WriteTemp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / name;
  std::ofstream(p) << text;
  return p.string();
}

TEST(Measured, ReplacesDeclaredFiguresAndFlagsModes) {
  const CompiledModel m = FromYaml(kModel);
  const MeasuredFigures f = LoadMeasuredFigures(WriteTemp("emaphm_measured.json", kSummary));
  ASSERT_EQ(f.modes.size(), 2u);
  const CompiledModel meas = ApplyMeasured(m, f, 2.0, 100.0);
  const int32_t a1 = m.num_sensors + m.Find("a1")->index;
  const int32_t a2 = m.num_sensors + m.Find("a2")->index;
  EXPECT_DOUBLE_EQ(meas.test_pd[a1], 0.4);
  EXPECT_DOUBLE_EQ(meas.test_pd[a2], 0.5);  // not measured: declared kept
  // pfa = 1 - exp(-0.1 per h * 2 h) = 0.18127
  EXPECT_NEAR(meas.test_pfa[a1], 1.0 - std::exp(-0.2), 1e-15);
  EXPECT_DOUBLE_EQ(meas.test_pfa[a2], 0.02);

  const MeasuredComparison c = CompareMeasured(m, meas, f, /*sensors_as_tests=*/false, 100.0);
  ASSERT_EQ(c.modes.size(), 2u);
  EXPECT_EQ(c.modes[0].id, "mA");
  EXPECT_NEAR(c.modes[0].declared, 0.95, 1e-12);
  EXPECT_TRUE(c.modes[0].outside);
  EXPECT_NEAR(c.modes[1].declared, 0.5, 1e-12);
  EXPECT_FALSE(c.modes[1].outside);
  ASSERT_EQ(c.algorithms.size(), 1u);
  EXPECT_DOUBLE_EQ(c.algorithms[0].declared_pd, 0.9);
  EXPECT_DOUBLE_EQ(c.algorithms[0].measured_pd, 0.4);
  const std::string table = RenderMeasuredComparison(c, f);
  EXPECT_NE(table.find("1 of 2 failure modes declared outside"), std::string::npos) << table;

  // Diagnosability's expected detection uses the measured pd: modes weighted by rate 1/2 each,
  // measured 0.5 (1 - 0.6 * 0.5) + 0.5 * 0.5 = 0.6 against declared 0.5 * 0.95 + 0.25 = 0.725.
  DiagnosabilityOptions o;
  o.sensors_as_tests = false;
  EXPECT_NEAR(AnalyzeDiagnosability(m, o).detection_expected_weighted, 0.725, 1e-12);
  EXPECT_NEAR(AnalyzeDiagnosability(meas, o).detection_expected_weighted, 0.6, 1e-12);
}

TEST(Measured, TradeObjectivePenalisesFalseAlarms) {
  const CompiledModel m = FromYaml(kModel);
  const Signatures sig = ComputeSignatures(m);
  TradeOptions o;
  const std::vector<uint8_t> all(static_cast<std::size_t>(m.num_tests()), 1);
  const TradePoint base = EvaluateFitted(m, sig, all, o);
  EXPECT_NEAR(base.false_alarm, 0.03, 1e-15);  // 0.01 + 0.02, the sensor none
  o.weight_false_alarm = 2.0;
  const TradePoint pen = EvaluateFitted(m, sig, all, o);
  EXPECT_NEAR(base.objective - pen.objective, 2.0 * 0.03, 1e-12);
  // The greedy search's incremental objective agrees with the full evaluation (checked inside).
  o.method = TradeMethod::kGreedy;
  const TradeResult r = AnalyzeTrade(m, o);
  EXPECT_NEAR(r.best.objective, EvaluateFitted(m, sig, [&] {
    std::vector<uint8_t> f(static_cast<std::size_t>(m.num_tests()), 0);
    for (int32_t t = 0; t < m.num_tests(); ++t) f[t] = m.test_baseline[t];
    for (int32_t t : r.best.selected) f[t] = 1;
    return f;
  }(), o).objective, 1e-12);
}

TEST(Measured, OtherFilesAndUnknownIdsAreInputErrors) {
  EXPECT_THROW((void)LoadMeasuredFigures(WriteTemp("emaphm_not_summary.json", R"({"a": 1})")),
               InputError);
  const CompiledModel m = FromYaml(kModel);
  MeasuredFigures f;
  f.source = "s.json";
  f.algorithms.push_back({"a9", 1, 0.5, 0.1, 0.9});
  EXPECT_THROW((void)ApplyMeasured(m, f, 1.0, 100.0), InputError);
}

// One wear mode watched by prognostic p (declared pd 0.8, lead 300 h) against a required lead
// of 100 h: declared effectiveness 0.8 min(1, 300 / 100) = 0.8 = the mode's coverage.
constexpr const char* kPrognosticModel = R"(
analysis:
  coverage: {required_lead_time_h: 100}
blocks: [{id: k}]
failure_modes:
  - {id: w, block: k, severity: 2, rate: 1, symptoms: [s_w]}
symptoms: [{id: s_w}]
algorithms:
  - {id: p, type: prognostic, detects: [s_w], detection_probability: 0.8, lead_time_h: 300}
  - {id: q, type: diagnostic, detects: [s_w], detection_probability: 0.9}
)";

std::string Evaluation(const std::string& algorithm, double lead_median_s) {
  return R"({"schema": "emaphm.prognostics.evaluation/1", "runs": 40,
   "warning": {"required_lead_s": 14400, "lower_quantile": 0.05, "lead_p10_s": 3600,
               "timely_probability": 0.6, "lead_median_s": )" +
         std::to_string(lead_median_s) + (algorithm.empty() ? "" : ", \"algorithm\": \"" + algorithm + "\"") +
         "}}";
}

double Coverage(const CompiledModel& m) {
  const CriticalityResult crit =
      AnalyzeCriticality(m, CriticalityOptions::FromModel(m.model.settings));
  return AnalyzeCoverage(m, crit, CoverageOptions::FromModel(m.model.settings)).modes[0].coverage;
}

// Measured by run-to-failure: P_w = 0.6, median lead 7200 s against the scenario's required
// 14400 s -> L = 7200 / 14400 * 100 h = 50 h, effectiveness 0.6 * 0.5 = 0.3. With a median lead
// of 28800 s, L = 200 h and the effectiveness is P_w = 0.6.
TEST(Measured, RunToFailureWarningsReplaceThePrognosticFigures) {
  const CompiledModel m = FromYaml(kPrognosticModel);
  EXPECT_NEAR(Coverage(m), 0.8, 1e-15);
  const int32_t p = m.num_sensors + m.Find("p")->index;
  const MeasuredFigures f = LoadMeasuredFigures(WriteTemp("emaphm_rtf.json", Evaluation("p", 7200)));
  ASSERT_EQ(f.prognostics.size(), 1u);
  EXPECT_FALSE(f.has_campaign);
  const CompiledModel meas = ApplyMeasured(m, f, 1.0, 100.0);
  EXPECT_DOUBLE_EQ(meas.test_pd[p], 0.6);
  EXPECT_DOUBLE_EQ(meas.test_lead_time_h[p], 50.0);
  EXPECT_NEAR(Coverage(meas), 0.3, 1e-15);
  const MeasuredComparison c = CompareMeasured(m, meas, f, false, 100.0);
  ASSERT_EQ(c.prognostics.size(), 1u);
  EXPECT_NEAR(c.prognostics[0].declared_effectiveness, 0.8, 1e-15);
  EXPECT_NEAR(c.prognostics[0].measured_effectiveness, 0.3, 1e-15);
  EXPECT_EQ(c.prognostics[0].runs, 40);
  const std::string table = RenderMeasuredComparison(c, f);
  EXPECT_EQ(table.find("failure modes declared outside"), std::string::npos) << table;
  EXPECT_NE(table.find("probability of a timely warning"), std::string::npos) << table;

  const MeasuredFigures g =
      LoadMeasuredFigures(WriteTemp("emaphm_rtf2.json", Evaluation("p", 28800)));
  EXPECT_NEAR(Coverage(ApplyMeasured(m, g, 1.0, 100.0)), 0.6, 1e-15);

  // A campaign summary and an evaluation together: both kinds of figures, both files named.
  const MeasuredFigures both = LoadMeasuredFigures(std::vector<std::string>{
      WriteTemp("emaphm_measured.json", kSummary), WriteTemp("emaphm_rtf.json", Evaluation("p", 7200))});
  EXPECT_EQ(both.modes.size(), 2u);
  EXPECT_EQ(both.prognostics.size(), 1u);
  EXPECT_NE(both.source.find("emaphm_measured.json, "), std::string::npos) << both.source;
}

TEST(Measured, RunToFailureEvaluationsMustNameAPrognosticAlgorithm) {
  const CompiledModel m = FromYaml(kPrognosticModel);
  const auto key_of = [&](const std::string& text, bool apply) -> std::string {
    try {
      const MeasuredFigures f = LoadMeasuredFigures(WriteTemp("emaphm_rtf_bad.json", text));
      if (apply) (void)ApplyMeasured(m, f, 1.0, 100.0);
    } catch (const InputError& e) {
      return e.key();
    }
    return "(no error)";
  };
  EXPECT_EQ(key_of(Evaluation("", 7200), false), "warning.algorithm");
  EXPECT_EQ(key_of(Evaluation("q", 7200), true), "warning.algorithm");     // diagnostic
  EXPECT_EQ(key_of(Evaluation("nope", 7200), true), "warning.algorithm");  // not in the model
  EXPECT_EQ(key_of(R"({"schema": "emaphm.prognostics.evaluation/1", "runs": 3})", false),
            "warning");
}

}  // namespace
}  // namespace emaphm::design
