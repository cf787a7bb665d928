// RunAnalyses (what `design analyze` runs and reports), Render, CheckModelFile, the scaled
// synthetic sizes, and the name tables of the design enums.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "emaphm/design/graph.h"
#include "emaphm/design/report.h"
#include "emaphm/design/report_json.h"
#include "emaphm/design/synth.h"

namespace emaphm::design {
namespace {

const std::string kPath = std::string(EMAPHM_SOURCE_DIR) + "/examples/models/ema-generic.yaml";

TEST(RunAnalyses, ReportsWhatWasAskedAndComputesCriticalityAsAnInput) {
  const CompiledModel m = LoadAndCompile(kPath);
  AnalysisRequest q;
  q.analyses = {Analysis::kCoverage};
  const DesignReport r = RunAnalyses(m, q);
  EXPECT_FALSE(r.criticality.has_value());  // computed for coverage, not reported
  EXPECT_FALSE(r.reliability || r.diagnosability || r.trade);
  EXPECT_TRUE(r.reachability.empty());
  ASSERT_TRUE(r.coverage.has_value());
  const CriticalityResult crit =
      AnalyzeCriticality(m, CriticalityOptions::FromModel(m.model.settings));
  const CoverageResult expected =
      AnalyzeCoverage(m, crit, CoverageOptions::FromModel(m.model.settings));
  EXPECT_EQ(r.coverage->mean_weighted, expected.mean_weighted);
  EXPECT_EQ(r.coverage->by_coverage, expected.by_coverage);
}

TEST(RunAnalyses, DefaultReachabilityTargetsAreTheHighRiskModes) {
  const CompiledModel m = LoadAndCompile(kPath);
  AnalysisRequest q;
  q.analyses = {Analysis::kReachability};
  const DesignReport r = RunAnalyses(m, q);
  const CriticalityResult crit =
      AnalyzeCriticality(m, CriticalityOptions::FromModel(m.model.settings));
  ASSERT_EQ(r.reachability.size(), crit.high_risk.size());
  for (std::size_t k = 0; k < crit.high_risk.size(); ++k) {
    EXPECT_EQ(r.reachability[k].target, m.node_id(crit.high_risk[k]));
    EXPECT_EQ(r.reachability[k].target_kind, EntityKind::kFailureMode);
  }
  q.targets = {"motor"};
  const DesignReport one = RunAnalyses(m, q);
  ASSERT_EQ(one.reachability.size(), 1u);
  EXPECT_EQ(one.reachability[0].target_kind, EntityKind::kBlock);
}

TEST(RunAnalyses, OverridesReplaceTheModelSettings) {
  const CompiledModel m = LoadAndCompile(kPath);
  AnalysisRequest q;  // everything
  q.operating_time_h = 10;
  q.horizon_h = 1000;
  q.steps = 4;
  q.budget_cost = 1500;
  const DesignReport r = RunAnalyses(m, q);
  ASSERT_TRUE(r.criticality && r.reliability && r.diagnosability && r.coverage && r.trade);
  EXPECT_EQ(r.criticality->operating_time_h, 10);
  EXPECT_EQ(r.reliability->times_h, (std::vector<double>{0, 250, 500, 750, 1000}));
  EXPECT_LE(r.trade->best.cost, 1500 * (1 + 1e-9));
  EXPECT_FALSE(r.reachability.empty());
}

TEST(RunAnalyses, AnInvalidOverrideNamesItsOption) {
  const CompiledModel m = LoadAndCompile(kPath);
  AnalysisRequest q;
  q.analyses = {Analysis::kReliability};
  q.horizon_h = 1e308;  // 1e308 * k overflows: the grid is not finite
  try {
    (void)RunAnalyses(m, q);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "'--horizon': the time grid must be finite, >= 0 and strictly increasing");
  }
}

TEST(Render, FormatsAreTheRenderers) {
  const CompiledModel m = LoadAndCompile(kPath);
  AnalysisRequest q;
  q.analyses = {Analysis::kCriticality, Analysis::kDiagnosability};
  const DesignReport r = RunAnalyses(m, q);
  EXPECT_EQ(Render(m, r, ReportFormat::kJson), ToJson(m, r).dump(2) + "\n");
  EXPECT_EQ(Render(m, r, ReportFormat::kJson), RenderJson(m, r));
  EXPECT_EQ(Render(m, r, ReportFormat::kCsv), RenderCsv(m, r));
  EXPECT_EQ(Render(m, r, ReportFormat::kTable), RenderTable(m, r));
  EXPECT_EQ(RenderCsv(m, r).rfind("# criticality\nmode,block,severity,", 0), 0u);
}

TEST(CheckModelFile, ReportsLoadAndCompileProblemsInFileOrder) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::path(::testing::TempDir()) / "design_check_test";
  fs::create_directories(dir);
  std::ofstream(dir / "phm.yaml") << "sensors:\n  - {id: t, observes: [nothing]}\n";
  std::ofstream(dir / "root.yaml")
      << "include: [phm.yaml]\nblocks:\n  - {id: a}\nfailure_modes:\n"
         "  - {id: m, block: b, severity: 2, rate: 1, symptoms: [s]}\n"
         "  - {id: n, block: a, severity: 9, rate: 1}\nsymptoms:\n  - {id: s, block: a}\n";
  const ModelCheck check = CheckModelFile((dir / "root.yaml").string());
  std::vector<std::string> errors;
  for (const InputError& e : check.problems.errors) errors.push_back(e.what());
  const std::string root = (dir / "root.yaml").string(), phm = (dir / "phm.yaml").string();
  // The load error (severity, line 6) and the dangling references found by compiling anyway
  // (line 5 of the root file, then the included file), sorted by file and position.
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0],
            root + ":5:20: 'failure_modes[0].block': unknown block 'b' (did you mean 'a'?)");
  EXPECT_EQ(errors[1].rfind(root + ":6:", 0), 0u) << errors[1];
  EXPECT_EQ(errors[2].rfind(phm + ":2:", 0), 0u) << errors[2];
  EXPECT_NE(errors[2].find("unknown symptom or effect 'nothing'"), std::string::npos);
  fs::remove_all(dir);
}

TEST(Synth, ScaledSizesAreThoseOfTheBenchmarkModel) {
  const SynthOptions o = SynthOptions::Scaled(10000, 1);
  const SynthOptions defaults;
  EXPECT_EQ(o.failure_modes, defaults.failure_modes);
  EXPECT_EQ(o.blocks, defaults.blocks);
  EXPECT_EQ(o.sensors, defaults.sensors);
  EXPECT_EQ(o.algorithms, defaults.algorithms);
  EXPECT_EQ(o.causal_links, defaults.causal_links);
  const SynthOptions small = SynthOptions::Scaled(7, 3);
  EXPECT_EQ(small.blocks, 2);  // at least a root and one block
  EXPECT_EQ(small.sensors, 1);
  EXPECT_EQ(small.algorithms, 1);
  EXPECT_EQ(small.causal_links, 35);
  EXPECT_EQ(small.seed, 3u);
}

template <typename E>
void ExpectRoundTrip(const std::vector<std::string>& names) {
  std::vector<std::string> got;
  for (const auto& e : EnumNames(E{})) {
    got.emplace_back(e.name);
    EXPECT_EQ(ParseEnumName<E>(e.name), e.value) << e.name;
  }
  EXPECT_EQ(got, names);
}

// The spellings are part of the file format and the JSON schema (docs/design-model.md).
TEST(EnumNames, DesignVocabularyAsDocumented) {
  ExpectRoundTrip<ConnectionType>({"mechanical", "electrical", "fluid", "signal", "thermal"});
  ExpectRoundTrip<EffectLevel>({"local", "next_higher", "end"});
  ExpectRoundTrip<AlgorithmType>({"bit", "diagnostic", "prognostic"});
  ExpectRoundTrip<OccurrenceMethod>({"rate_limits", "mil1629a"});
  ExpectRoundTrip<RiskRegion>({"low", "medium", "high"});
  ExpectRoundTrip<CoverageCondition>({"ok", "warning", "alarm"});
  ExpectRoundTrip<TradeMethod>({"auto", "greedy", "exact"});
  ExpectRoundTrip<NodeKind>({"failure_mode", "symptom", "effect"});
  ExpectRoundTrip<EntityKind>(
      {"block", "failure_mode", "symptom", "effect", "sensor", "algorithm", "maintenance"});
  ExpectRoundTrip<GraphView>({"functional", "propagation", "both"});
  ExpectRoundTrip<ReportFormat>({"table", "json", "csv"});
  ExpectRoundTrip<Analysis>(
      {"criticality", "reliability", "reachability", "diagnosability", "coverage", "trade"});
}

}  // namespace
}  // namespace emaphm::design
