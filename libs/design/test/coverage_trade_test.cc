// Prognostic coverage and the trade study on hand-worked models.
#include <gtest/gtest.h>

#include <cmath>

#include "emaphm/design/analyses.h"
#include "emaphm/design/synth.h"
#include "test_util.h"

namespace emaphm::design {
namespace {

using testing::FromYaml;
using testing::ModeIndex;
using testing::TestIndex;

// Causal chain a -> b -> c, plus independent d (low risk) and e (high risk).
//   p1 prognostic on s_a: pd 0.8, lead 50 h  -> e1 = 0.8 * min(1, 50/100)  = 0.4
//   p2 prognostic on s_b: pd 0.5, lead 200 h -> e2 = 0.5 * min(1, 200/100) = 0.5
//   p4 prognostic on s_c: pd 1.0, lead 100 h -> e4 = 1.0
//   q  diagnostic on s_a (not prognostic: never counts)
// Coverage C = 1 - prod (1 - e_p) over prognostic algorithms on the paths leading to the mode:
//   a: {p1}          -> 0.4
//   b: {p1, p2}      -> 1 - 0.6 * 0.5 = 0.7
//   c: {p1, p2, p4}  -> 1 - 0.6 * 0.5 * 0 = 1.0  (p4 watches c's own symptom)
//   d, e: {}         -> 0
// p4 sees c's symptom only, so it does not cover a or b (c happens after them).
constexpr const char* kCoverage = R"(
analysis:
  coverage: {required_lead_time_h: 100, critical: {ok: 0.9, warning: 0.5},
             other: {ok: 0.5, warning: 0.2}}
blocks: [{id: k}]
failure_modes:
  - {id: a, block: k, severity: 1, rate: 5, safety_critical: true, causes: [b], symptoms: [s_a]}
  - {id: b, block: k, severity: 3, rate: 5, causes: [c], symptoms: [s_b]}
  - {id: c, block: k, severity: 2, rate: 5, flight_critical: true, symptoms: [s_c]}
  - {id: d, block: k, severity: 4, rate: 0.01, symptoms: [s_d]}
  - {id: e, block: k, severity: 2, rate: 5, symptoms: [s_d]}
symptoms: [{id: s_a}, {id: s_b}, {id: s_c}, {id: s_d}]
algorithms:
  - {id: p1, type: prognostic, detects: [s_a], detection_probability: 0.8, lead_time_h: 50}
  - {id: p2, type: prognostic, detects: [s_b], detection_probability: 0.5, lead_time_h: 200}
  - {id: p4, type: prognostic, detects: [s_c], detection_probability: 1.0, lead_time_h: 100}
  - {id: q, type: diagnostic, detects: [s_a], detection_probability: 1.0}
)";

TEST(Coverage, HandWorkedValuesAndConditions) {
  const CompiledModel m = FromYaml(kCoverage);
  const CriticalityResult crit =
      AnalyzeCriticality(m, CriticalityOptions::FromModel(m.model.settings));
  const CoverageResult c = AnalyzeCoverage(m, crit, CoverageOptions::FromModel(m.model.settings));
  auto cov = [&](const char* id) { return c.modes[ModeIndex(m, id)]; };
  EXPECT_NEAR(cov("a").coverage, 0.4, 1e-15);
  EXPECT_NEAR(cov("b").coverage, 0.7, 1e-15);
  EXPECT_NEAR(cov("c").coverage, 1.0, 1e-15);
  EXPECT_EQ(cov("d").coverage, 0.0);
  EXPECT_EQ(cov("a").algorithms, (std::vector<int32_t>{TestIndex(m, "p1")}));
  EXPECT_EQ(cov("b").algorithms, (std::vector<int32_t>{TestIndex(m, "p1"), TestIndex(m, "p2")}));
  // Regions (default levels/matrix): a (I, C) high, b (III, C) medium, c (II, C) high,
  // d (IV, E) low, e (II, C) high.
  // Conditions:
  //   a: sc, 0.4 < warning 0.5 of critical modes, high region   -> alarm
  //   b: not critical, 0.7 >= ok 0.5                             -> ok
  //   c: fc, 1.0 >= 0.9                                          -> ok
  //   d: not critical, 0 < 0.2 but low region (no alarm there)   -> warning
  //   e: not critical, 0 < 0.2, high region                      -> alarm
  EXPECT_EQ(cov("a").condition, CoverageCondition::kAlarm);
  EXPECT_EQ(cov("b").condition, CoverageCondition::kOk);
  EXPECT_EQ(cov("c").condition, CoverageCondition::kOk);
  EXPECT_EQ(cov("d").condition, CoverageCondition::kWarning);
  EXPECT_EQ(cov("d").region, RiskRegion::kLow);
  EXPECT_EQ(cov("e").condition, CoverageCondition::kAlarm);
  EXPECT_EQ(cov("a").area, "sc");
  EXPECT_EQ(cov("c").area, "fc");
  EXPECT_EQ(cov("b").area, "-");
  EXPECT_EQ(c.counts[0][2], 1);  // sc alarm: a
  EXPECT_EQ(c.counts[1][0], 1);  // fc ok: c
  EXPECT_EQ(c.counts[2][1], 1);  // other warning: d
  // Sorted view, least covered first; ties by id: d, e (0), a (0.4), b (0.7), c (1).
  std::vector<std::string> order;
  for (int32_t i : c.by_coverage) order.push_back(m.node_id(i));
  EXPECT_EQ(order, (std::vector<std::string>{"d", "e", "a", "b", "c"}));
  // Rate-weighted mean: weights 5, 5, 5, 0.01, 5 over 20.01.
  EXPECT_NEAR(c.mean_weighted, (5 * 0.4 + 5 * 0.7 + 5 * 1.0) / 20.01, 1e-12);
}

TEST(Coverage, UnfittedAlgorithmDoesNotCover) {
  const CompiledModel m = FromYaml(kCoverage);
  const CriticalityResult crit =
      AnalyzeCriticality(m, CriticalityOptions::FromModel(m.model.settings));
  CoverageOptions o = CoverageOptions::FromModel(m.model.settings);
  o.fitted.assign(m.num_tests(), 1);
  o.fitted[TestIndex(m, "p1")] = 0;
  const CoverageResult c = AnalyzeCoverage(m, crit, o);
  EXPECT_EQ(c.modes[ModeIndex(m, "a")].coverage, 0.0);
  EXPECT_NEAR(c.modes[ModeIndex(m, "b")].coverage, 0.5, 1e-15);
}

// Trade study where greedy (gain per cost) is not optimal. Three modes with disjoint symptoms,
// rates 7, 5, 5 (weights 7/17, 5/17, 5/17); sensors A (cost 6) sees m_a, B (5) m_b, C (5) m_c.
// Objective = detection only; budget 10.
//   greedy ratios: A (7/17)/6 = 0.0686 > B, C (5/17)/5 = 0.0588 -> picks A; B or C would bring
//   the cost to 11 > 10 -> stops at J = 7/17 = 0.4118.
//   exact: {B, C} costs 10 and detects 10/17 = 0.5882, the optimum (the only other feasible
//   sets are {}, {A}, {B}, {C}).
constexpr const char* kTrade = R"(
blocks: [{id: k}]
failure_modes:
  - {id: m_a, block: k, severity: 3, rate: 7, symptoms: [s_a]}
  - {id: m_b, block: k, severity: 3, rate: 5, symptoms: [s_b]}
  - {id: m_c, block: k, severity: 3, rate: 5, symptoms: [s_c]}
symptoms: [{id: s_a}, {id: s_b}, {id: s_c}]
sensors:
  - {id: A, observes: [s_a], cost: 6}
  - {id: B, observes: [s_b], cost: 5}
  - {id: C, observes: [s_c], cost: 5}
)";

TradeOptions DetectionOnly(double budget, TradeMethod method) {
  TradeOptions o;
  o.budget_cost = budget;
  o.weight_detection = 1;
  o.weight_isolation = 0;
  o.weight_coverage = 0;
  o.method = method;
  return o;
}

TEST(Trade, ExactFindsTheKnownOptimumGreedyDoesNot) {
  const CompiledModel m = FromYaml(kTrade);
  const TradeResult exact = AnalyzeTrade(m, DetectionOnly(10, TradeMethod::kExact));
  EXPECT_EQ(exact.method, TradeMethod::kExact);
  EXPECT_EQ(exact.best.selected, (std::vector<int32_t>{TestIndex(m, "B"), TestIndex(m, "C")}));
  EXPECT_NEAR(exact.best.objective, 10.0 / 17.0, 1e-12);
  EXPECT_NEAR(exact.best.cost, 10.0, 1e-12);
  EXPECT_EQ(exact.evaluations, 8 + 2);  // 2^3 subsets + baseline + all
  for (bool lazy : {true, false}) {
    TradeOptions o = DetectionOnly(10, TradeMethod::kGreedy);
    o.lazy_greedy = lazy;
    const TradeResult greedy = AnalyzeTrade(m, o);
    EXPECT_EQ(greedy.best.selected, (std::vector<int32_t>{TestIndex(m, "A")}));
    EXPECT_NEAR(greedy.best.objective, 7.0 / 17.0, 1e-12);
    EXPECT_LE(greedy.best.objective, exact.best.objective);
    ASSERT_EQ(greedy.greedy_path.size(), 2u);  // baseline, then + A
  }
  // Unlimited budget: both reach everything.
  const TradeResult all = AnalyzeTrade(m, DetectionOnly(0, TradeMethod::kGreedy));
  EXPECT_NEAR(all.best.objective, 1.0, 1e-12);
}

TEST(Trade, ParetoFrontOfCostAgainstIsolation) {
  const CompiledModel m = FromYaml(kTrade);
  TradeOptions o = DetectionOnly(10, TradeMethod::kExact);
  const TradeResult r = AnalyzeTrade(m, o);
  // Disjoint signatures: isolation = detection. All 8 sets: {} 0:0, B/C 5:5/17, A 6:7/17,
  // BC 10:10/17, AB/AC 11:12/17, ABC 16:17/17 -> six non-dominated points.
  ASSERT_EQ(r.pareto.size(), 6u);
  const double cost[] = {0, 5, 6, 10, 11, 16};
  const double iso[] = {0, 5.0 / 17, 7.0 / 17, 10.0 / 17, 12.0 / 17, 1.0};
  for (std::size_t k = 0; k < 6; ++k) {
    EXPECT_NEAR(r.pareto[k].cost, cost[k], 1e-12);
    EXPECT_NEAR(r.pareto[k].isolation, iso[k], 1e-12);
  }
}

TEST(Trade, BaselineIsAlwaysFittedAndFreeOfBudget) {
  std::string text = kTrade;
  text.replace(text.find("cost: 6}"), 8, "cost: 6, baseline: true}");
  const CompiledModel m = FromYaml(text);
  const TradeResult r = AnalyzeTrade(m, DetectionOnly(5, TradeMethod::kAuto));
  EXPECT_EQ(r.method, TradeMethod::kExact);
  EXPECT_EQ(r.baseline, (std::vector<int32_t>{TestIndex(m, "A")}));
  EXPECT_NEAR(r.none.objective, 7.0 / 17.0, 1e-12);
  // Budget 5 buys B or C on top of A; ties go to the lexicographically first set, {B}.
  EXPECT_EQ(r.best.selected, (std::vector<int32_t>{TestIndex(m, "B")}));
  EXPECT_NEAR(r.best.objective, 12.0 / 17.0, 1e-12);
}

TEST(Trade, AlgorithmMoveBringsItsSensors) {
  // The sensor alone sees nothing useful; the algorithm needs it. Greedy must buy both.
  const CompiledModel m = FromYaml(R"(
blocks: [{id: k}]
failure_modes:
  - {id: m1, block: k, severity: 3, rate: 1, symptoms: [s1]}
symptoms: [{id: s1}]
sensors: [{id: raw, observes: [], cost: 3}]
algorithms: [{id: alg, type: diagnostic, sensors: [raw], detects: [s1], cost: 1}]
)");
  const TradeResult r = AnalyzeTrade(m, DetectionOnly(4, TradeMethod::kGreedy));
  EXPECT_EQ(r.best.selected.size(), 2u);
  EXPECT_NEAR(r.best.detection, 1.0, 1e-12);
  const TradeResult tight = AnalyzeTrade(m, DetectionOnly(3.5, TradeMethod::kGreedy));
  EXPECT_TRUE(tight.best.selected.empty());
}

TEST(Trade, EvaluationAgreesWithDiagnosabilityAndCoverage) {
  const CompiledModel m = FromYaml(kCoverage);
  TradeOptions o = TradeOptions::FromModel(m.model.settings);
  const TradeResult r = AnalyzeTrade(m, o);
  const DiagnosabilityResult d = AnalyzeDiagnosability(m, DiagnosabilityOptions{});
  const CriticalityResult crit =
      AnalyzeCriticality(m, CriticalityOptions::FromModel(m.model.settings));
  const CoverageResult c = AnalyzeCoverage(m, crit, CoverageOptions::FromModel(m.model.settings));
  EXPECT_NEAR(r.all.detection, d.detection_weighted, 1e-12);
  EXPECT_NEAR(r.all.isolation, d.isolation_mode_weighted[0], 1e-12);
  EXPECT_NEAR(r.all.coverage, c.mean_weighted, 1e-12);
}

TEST(Trade, GreedyOnASyntheticModelStaysWithinBudget) {
  SynthOptions so;
  so.failure_modes = 800;
  so.blocks = 160;
  so.sensors = 24;
  so.algorithms = 16;
  so.causal_links = 4000;
  so.seed = 11;
  const CompiledModel m = CompileOrThrow(SynthesizeModel(so));
  for (bool lazy : {true, false}) {
    TradeOptions o;
    o.method = TradeMethod::kGreedy;
    o.budget_cost = 20000;
    o.lazy_greedy = lazy;
    const TradeResult r = AnalyzeTrade(m, o);  // checks incremental == full evaluation inside
    EXPECT_LE(r.best.cost, 20000.0 + 1e-6);
    EXPECT_GE(r.best.objective, r.none.objective);
    for (std::size_t k = 1; k < r.greedy_path.size(); ++k) {
      EXPECT_GT(r.greedy_path[k].objective, r.greedy_path[k - 1].objective - 1e-12);
    }
  }
}

}  // namespace
}  // namespace emaphm::design
