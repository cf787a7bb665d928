// The bundled generic EMA model: loads cleanly, is big enough, flags the reference study's four
// modes as high risk, and its analyses do not depend on the order of the input.
#include <gtest/gtest.h>

#include <algorithm>

#include "emaphm/core/random.h"
#include "emaphm/design/analyses.h"
#include "emaphm/design/graph.h"
#include "emaphm/design/report_json.h"

namespace emaphm::design {
namespace {

const std::string kPath = std::string(EMAPHM_SOURCE_DIR) + "/examples/models/ema-generic.yaml";

DesignReport RunAll(const CompiledModel& m) {
  const ModelSettings& s = m.model.settings;
  DesignReport r;
  r.criticality = AnalyzeCriticality(m, CriticalityOptions::FromModel(s));
  r.reliability = AnalyzeReliability(m, ReliabilityOptions::FromModel(s));
  for (int32_t i : r.criticality->high_risk)
    r.reachability.push_back(AnalyzeReachability(m, {m.node_id(i)}));
  r.reachability.push_back(AnalyzeReachability(m, {"motor"}));
  r.diagnosability = AnalyzeDiagnosability(m, DiagnosabilityOptions{});
  r.coverage = AnalyzeCoverage(m, *r.criticality, CoverageOptions::FromModel(s));
  r.trade = AnalyzeTrade(m, TradeOptions::FromModel(s));
  return r;
}

TEST(BundledModel, LoadsWithoutProblems) {
  Problems problems;
  Model model = LoadModelFile(kPath, &problems);
  const CompiledModel m = Compile(std::move(model), &problems);
  for (const InputError& e : problems.errors) ADD_FAILURE() << e.what();
  for (const InputError& w : problems.warnings) ADD_FAILURE() << "warning: " << w.what();
  EXPECT_GE(m.num_modes, 30);
  EXPECT_GE(m.num_sensors, 5);
  EXPECT_GE(m.num_algorithms, 10);
  EXPECT_EQ(m.model.files.size(), 2u);  // the PHM design is an included file
}

TEST(BundledModel, ReferenceStudyModesAreHighRiskAndLinkedToTheSimulator) {
  const CompiledModel m = LoadAndCompile(kPath);
  const CriticalityResult c =
      AnalyzeCriticality(m, CriticalityOptions::FromModel(m.model.settings));
  std::vector<std::string> high;
  for (int32_t i : c.high_risk) high.push_back(m.node_id(i));
  struct Expect {
    const char* mode;
    const char* target;
    const char* kind;
  };
  // Winding short, bearing wear/friction, position sensor fault, loss of motor power.
  for (const Expect& e :
       {Expect{"motor.winding_short", "test.motor.phase_a.turns_fraction", "gain"},
        Expect{"motor.bearing_wear", "test.bearing.friction", "offset"},
        Expect{"lvdt.bias", "test.sensor.ram_position", "bias"},
        Expect{"power.loss_of_motor_power", "test.supply.connected", "gain"}}) {
    EXPECT_NE(std::find(high.begin(), high.end(), e.mode), high.end()) << e.mode;
    const auto found = m.Find(e.mode);
    ASSERT_TRUE(found);
    const auto& sim = m.model.failure_modes[found->index].simulator;
    ASSERT_TRUE(sim.has_value()) << e.mode;
    EXPECT_EQ(sim->target, e.target);
    EXPECT_EQ(sim->kind, e.kind);
  }
}

TEST(BundledModel, AnalysesGiveSensibleFigures) {
  const CompiledModel m = LoadAndCompile(kPath);
  const DesignReport r = RunAll(m);
  EXPECT_GT(r.diagnosability->detection, 0.9);
  EXPECT_TRUE(r.diagnosability->undetected.empty());
  EXPECT_GE(r.trade->best.objective, r.trade->none.objective);
  EXPECT_LE(r.trade->best.cost, m.model.settings.budget_cost + 1e-9);
  EXPECT_EQ(r.trade->method, TradeMethod::kExact);
  // The exact optimum is at least as good as the greedy one under the same budget.
  TradeOptions g = TradeOptions::FromModel(m.model.settings);
  g.method = TradeMethod::kGreedy;
  EXPECT_GE(r.trade->best.objective + 1e-12, AnalyzeTrade(m, g).best.objective);
  const std::string table = RenderTable(m, r);
  EXPECT_NE(table.find("severity \\ level"), std::string::npos);
  EXPECT_NE(table.find("Ambiguity groups"), std::string::npos);
  EXPECT_NE(table.find("By area and condition"), std::string::npos);
  EXPECT_FALSE(ToDot(m, GraphView::kBoth).empty());
  EXPECT_FALSE(RenderCsv(m, r).empty());
}

template <typename T>
void Shuffle(std::vector<T>* v, RandomStream& rng) {
  for (std::size_t i = v->size(); i > 1; --i) {
    std::swap((*v)[i - 1], (*v)[static_cast<std::size_t>(rng.Uniform() * i) % i]);
  }
}

TEST(BundledModel, PermutingTheInputChangesNothing) {
  Problems problems;
  const Model original = LoadModelFile(kPath, &problems);
  ASSERT_TRUE(problems.ok());
  const std::string reference =
      ToJson(CompileOrThrow(original), RunAll(CompileOrThrow(original))).dump();
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    RandomStream rng(seed, "design.test.permute");
    Model p = original;
    Shuffle(&p.blocks, rng);
    Shuffle(&p.connections, rng);
    Shuffle(&p.failure_modes, rng);
    Shuffle(&p.symptoms, rng);
    Shuffle(&p.effects, rng);
    Shuffle(&p.sensors, rng);
    Shuffle(&p.algorithms, rng);
    Shuffle(&p.maintenance, rng);
    for (FailureMode& f : p.failure_modes) {
      Shuffle(&f.causes, rng);
      Shuffle(&f.symptoms, rng);
    }
    for (Sensor& s : p.sensors) Shuffle(&s.observes, rng);
    for (Algorithm& a : p.algorithms) {
      Shuffle(&a.sensors, rng);
      Shuffle(&a.detects, rng);
    }
    const CompiledModel m = CompileOrThrow(p);
    EXPECT_EQ(ToJson(m, RunAll(m)).dump(), reference) << "seed " << seed;
  }
}

}  // namespace
}  // namespace emaphm::design
