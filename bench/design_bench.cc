// Design analyses on the synthetic scale model of issue 3: 10,000 failure modes, 2,000 blocks,
// 300 sensors + 200 algorithms, 50,000 causal links (`emaphm design synth` defaults, seed 1).
// Every analysis except the exact trade study must take < 1 s on one core.
//
//   ninja -C build-design design_bench && build-design/bench/design_bench
#include <benchmark/benchmark.h>

#include <memory>

#include "emaphm/design/analyses.h"
#include "emaphm/design/report_json.h"
#include "emaphm/design/synth.h"

namespace {

using namespace emaphm::design;

const Model& SynthModel() {
  static const Model model = SynthesizeModel(SynthOptions{});
  return model;
}

const CompiledModel& Compiled() {
  static const CompiledModel cm = CompileOrThrow(SynthModel());
  return cm;
}

const std::string& SynthYaml() {
  static const std::string text = ModelToYaml(SynthModel());
  return text;
}

void BM_Synthesize(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(SynthesizeModel(SynthOptions{}));
}
BENCHMARK(BM_Synthesize)->Unit(benchmark::kMillisecond);

void BM_LoadYaml(benchmark::State& state) {
  const std::string& text = SynthYaml();
  for (auto _ : state) {
    Problems problems;
    benchmark::DoNotOptimize(LoadModelString(text, "synth.yaml", &problems));
  }
  state.counters["bytes"] = static_cast<double>(text.size());
}
BENCHMARK(BM_LoadYaml)->Unit(benchmark::kMillisecond);

void BM_Compile(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(CompileOrThrow(SynthModel()));
  const CompiledModel& cm = Compiled();
  state.counters["modes"] = cm.num_modes;
  state.counters["nodes"] = cm.num_nodes();
  state.counters["causal_links"] = static_cast<double>(cm.causal_out.cols.size());
  state.counters["tests"] = cm.num_tests();
  state.counters["blocks"] = cm.num_blocks();
}
BENCHMARK(BM_Compile)->Unit(benchmark::kMillisecond);

void BM_Criticality(benchmark::State& state) {
  const CompiledModel& cm = Compiled();
  const auto options = CriticalityOptions::FromModel(cm.model.settings);
  for (auto _ : state) benchmark::DoNotOptimize(AnalyzeCriticality(cm, options));
}
BENCHMARK(BM_Criticality)->Unit(benchmark::kMillisecond);

void BM_Reliability(benchmark::State& state) {
  const CompiledModel& cm = Compiled();
  const auto options = ReliabilityOptions::FromModel(cm.model.settings);
  uint64_t paths = 0;
  for (auto _ : state) {
    auto r = AnalyzeReliability(cm, options);
    paths = r.paths.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["paths"] = static_cast<double>(paths);
}
BENCHMARK(BM_Reliability)->Unit(benchmark::kMillisecond);

void BM_ReachabilityBlock(benchmark::State& state) {
  const CompiledModel& cm = Compiled();
  ReachabilityOptions options{cm.model.blocks[1].id};  // a subsystem (LRU) and its contents
  for (auto _ : state) benchmark::DoNotOptimize(AnalyzeReachability(cm, options));
}
BENCHMARK(BM_ReachabilityBlock)->Unit(benchmark::kMillisecond);

void BM_ReachabilityAllHighRisk(benchmark::State& state) {
  const CompiledModel& cm = Compiled();
  const auto crit = AnalyzeCriticality(cm, CriticalityOptions::FromModel(cm.model.settings));
  for (auto _ : state) {
    for (int32_t m : crit.high_risk) {
      benchmark::DoNotOptimize(AnalyzeReachability(cm, {cm.node_id(m)}));
    }
  }
  state.counters["targets"] = static_cast<double>(crit.high_risk.size());
}
BENCHMARK(BM_ReachabilityAllHighRisk)->Unit(benchmark::kMillisecond);

void BM_Diagnosability(benchmark::State& state) {
  const CompiledModel& cm = Compiled();
  DiagnosabilityOptions options;
  std::size_t groups = 0;
  for (auto _ : state) {
    auto r = AnalyzeDiagnosability(cm, options);
    groups = r.groups.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["groups"] = static_cast<double>(groups);
}
BENCHMARK(BM_Diagnosability)->Unit(benchmark::kMillisecond);

void BM_Coverage(benchmark::State& state) {
  const CompiledModel& cm = Compiled();
  const auto crit = AnalyzeCriticality(cm, CriticalityOptions::FromModel(cm.model.settings));
  const auto options = CoverageOptions::FromModel(cm.model.settings);
  for (auto _ : state) benchmark::DoNotOptimize(AnalyzeCoverage(cm, crit, options));
}
BENCHMARK(BM_Coverage)->Unit(benchmark::kMillisecond);

void BM_TradeGreedy(benchmark::State& state) {
  const CompiledModel& cm = Compiled();
  TradeOptions options = TradeOptions::FromModel(cm.model.settings);
  options.method = TradeMethod::kGreedy;
  options.budget_cost = static_cast<double>(state.range(0));
  std::size_t steps = 0;
  for (auto _ : state) {
    auto r = AnalyzeTrade(cm, options);
    steps = r.greedy_path.size();
    benchmark::DoNotOptimize(r);
  }
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_TradeGreedy)->Arg(100000)->Arg(0)->Unit(benchmark::kMillisecond);

void BM_AllReports(benchmark::State& state) {
  const CompiledModel& cm = Compiled();
  for (auto _ : state) {
    DesignReport r;
    r.criticality = AnalyzeCriticality(cm, CriticalityOptions::FromModel(cm.model.settings));
    r.diagnosability = AnalyzeDiagnosability(cm, DiagnosabilityOptions{});
    r.coverage = AnalyzeCoverage(cm, *r.criticality, CoverageOptions::FromModel(cm.model.settings));
    benchmark::DoNotOptimize(ToJson(cm, r).dump());
  }
}
BENCHMARK(BM_AllReports)->Unit(benchmark::kMillisecond);

// The bundled generic EMA model: exact trade study (2^14 candidate sets) and all analyses.
const CompiledModel& Bundled() {
  static const CompiledModel cm =
      LoadAndCompile(std::string(EMAPHM_SOURCE_DIR) + "/examples/models/ema-generic.yaml");
  return cm;
}

void BM_BundledTradeExact(benchmark::State& state) {
  const CompiledModel& cm = Bundled();
  TradeOptions options = TradeOptions::FromModel(cm.model.settings);
  options.method = TradeMethod::kExact;
  int64_t evaluations = 0;
  for (auto _ : state) {
    auto r = AnalyzeTrade(cm, options);
    evaluations = r.evaluations;
    benchmark::DoNotOptimize(r);
  }
  state.counters["evaluations"] = static_cast<double>(evaluations);
}
BENCHMARK(BM_BundledTradeExact)->Unit(benchmark::kMillisecond);

void BM_BundledAllButTrade(benchmark::State& state) {
  const CompiledModel& cm = Bundled();
  const ModelSettings& s = cm.model.settings;
  for (auto _ : state) {
    DesignReport r;
    r.criticality = AnalyzeCriticality(cm, CriticalityOptions::FromModel(s));
    r.reliability = AnalyzeReliability(cm, ReliabilityOptions::FromModel(s));
    for (int32_t m : r.criticality->high_risk) {
      r.reachability.push_back(AnalyzeReachability(cm, {cm.node_id(m)}));
    }
    r.diagnosability = AnalyzeDiagnosability(cm, DiagnosabilityOptions{});
    r.coverage = AnalyzeCoverage(cm, *r.criticality, CoverageOptions::FromModel(s));
    benchmark::DoNotOptimize(RenderTable(cm, r));
  }
}
BENCHMARK(BM_BundledAllButTrade)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
