// Speed of the prognoser (issue 14 target: one update plus a 1,000-sample prediction in at
// most 5 ms). Data: a synthetic-law trajectory of each bundled example (examples/prognostics),
// replayed measurement by measurement; the filter restarts at the start of life when the
// trajectory ends (outside the timed region).
// Also the run-to-failure target: a simulated 24 h trajectory with its health checks and
// diagnosis in at most 30 s on one core (BM_RunToFailure24h).
//   ./build/bench/prognostics_bench --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include <string>

#include "emaphm/prognostics/config.h"
#include "emaphm/prognostics/synthetic.h"
#include "emaphm/workflow/run_to_failure.h"

namespace pg = emaphm::prognostics;
namespace dg = emaphm::degradation;

namespace {

const char* const kExamples[3] = {"bearing-wear", "screw-wear", "winding-insulation"};

pg::PrognosticsConfig Example(int index) {
  return pg::LoadPrognosticsConfig(std::string(EMAPHM_SOURCE_DIR) + "/examples/prognostics/" +
                                   kExamples[index] + ".yaml");
}

// Replays one trajectory through the filter; `predict` adds a prediction per update.
void Replay(benchmark::State& state, pg::PrognosticsConfig c, bool update, bool predict) {
  const pg::PrognoserModel model = pg::MakePrognoserModel(c);
  const pg::SyntheticTrajectory tr = pg::GenerateTrajectory(c.progression, c.usage, c.synthetic,
                                                            c.prognoser.end_of_life_severity, 7);
  const pg::MeasurementSeries& s = tr.series;
  pg::PrognoserData data(model);
  pg::Initialize(model, &data, 0.0);
  pg::RulPrediction out;
  std::size_t k = s.time.size() / 2;  // start mid-life: the particles carry information
  for (std::size_t j = 0; j < k; ++j) {
    pg::Update(model, &data, s.time[j], s.value[j], s.sigma[j], s.stress[j]);
  }
  for (auto _ : state) {
    if (k == s.time.size()) {
      state.PauseTiming();
      pg::Initialize(model, &data, 0.0);
      k = 0;
      state.ResumeTiming();
    }
    if (update) pg::Update(model, &data, s.time[k], s.value[k], s.sigma[k], s.stress[k]);
    if (predict) pg::Predict(model, &data, &out);
    benchmark::DoNotOptimize(out.quantiles[50]);
    ++k;
  }
  state.counters["particles"] = c.prognoser.particles;
  state.counters["samples"] = c.prognoser.prediction_samples;
}

// The bundled configurations: 1000 particles, 1000 samples, future use as 5-minute missions.
void BM_UpdateAndPredict(benchmark::State& state) {
  Replay(state, Example(static_cast<int>(state.range(0))), true, true);
  state.SetLabel(kExamples[state.range(0)]);
}
BENCHMARK(BM_UpdateAndPredict)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

void BM_UpdateOnly(benchmark::State& state) {
  Replay(state, Example(static_cast<int>(state.range(0))), true, false);
  state.SetLabel(kExamples[state.range(0)]);
}
BENCHMARK(BM_UpdateOnly)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

void BM_PredictOnly(benchmark::State& state) {
  Replay(state, Example(static_cast<int>(state.range(0))), false, true);
  state.SetLabel(kExamples[state.range(0)]);
}
BENCHMARK(BM_PredictOnly)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

// Alternatives side by side on the bearing example: particle count, future use known
// (deterministic, closed-form RUL) or missions (inverse Gaussian), and a drifting wear rate
// (the prediction in 16 segments per sample).
void BM_BearingVariant(benchmark::State& state) {
  pg::PrognosticsConfig c = Example(0);
  const int variant = static_cast<int>(state.range(0));
  if (variant == 1) c.prognoser.particles = 5000;
  if (variant == 2) c.usage.mission_duration = 0.0;
  if (variant == 3) c.progression.wear.rate_volatility = 1e-4;
  static const char* const kLabels[4] = {"1000 particles, missions", "5000 particles, missions",
                                         "1000 particles, known use", "1000 particles, drift"};
  Replay(state, c, true, true);
  state.SetLabel(kLabels[variant]);
}
BENCHMARK(BM_BearingVariant)->DenseRange(0, 3)->Unit(benchmark::kMicrosecond);

// One whole synthetic-law evaluation run (a day of 60 s measurements, a prediction every
// 900 s, the metrics), the unit of `prognose evaluate --synthetic`.
void BM_EvaluateOneTrajectory(benchmark::State& state) {
  const pg::PrognosticsConfig c = Example(static_cast<int>(state.range(0)));
  const pg::PrognoserModel model = pg::MakePrognoserModel(c);
  pg::EvaluationOptions o;
  o.runs = 1;
  o.synthetic = c.synthetic;
  o.tracking = c.tracking;
  o.metrics = c.metrics;
  uint64_t seed = 1;
  for (auto _ : state) {
    o.first_seed = seed++;
    const pg::EvaluationSummary s = pg::EvaluateSynthetic(model, c.usage, o);
    benchmark::DoNotOptimize(s.evaluated);
  }
  state.SetLabel(kExamples[state.range(0)]);
}
BENCHMARK(BM_EvaluateOneTrajectory)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// A simulated 24 h of the bundled run-to-failure scenarios (examples/prognostics/rtf-*.yaml):
// 144 reduced-fidelity cycles (600 s of service each, thermal state carried) and 48
// full-fidelity 3 s health checks diagnosed with the bundled calibration, then tracked by the
// prognoser. The end-of-life threshold is raised out of reach so every iteration is the whole
// 24 h; the bench (test beds, calibration, usage characterisation) is built outside the loop.
void BM_RunToFailure24h(benchmark::State& state) {
  // 0 bearing wear, 1 insulation, 2 screw wear (lost-motion indicator on a reversing-load
  // check).
  const int example = static_cast<int>(state.range(0));
  const char* const names[3] = {"bearing-wear", "winding-insulation", "screw-wear"};
  const std::string dir = std::string(EMAPHM_SOURCE_DIR) + "/examples/prognostics/";
  pg::PrognosticsConfig c = pg::LoadPrognosticsConfig(dir + names[example] + ".yaml");
  emaphm::workflow::RtfScenario s =
      emaphm::workflow::LoadRunToFailureScenario(dir + "rtf-" + names[example] + ".yaml");
  s.max_service_time = 86400.0;
  s.end_of_life.severity = example == 2 ? 1.0e-3 : 0.99;  // out of reach: the whole day
  s.end_of_life.current_limit_fraction = s.end_of_life.tracking_tolerance = 1e9;
  const emaphm::workflow::RunToFailureBench bench(s, c);
  pg::PrognoserOptions po = c.prognoser;
  po.end_of_life_severity = bench.end_of_life_severity();
  pg::PrognoserModel model = pg::MakePrognoserModel(c.progression, bench.mission_usage(), po);
  model.stress_variance_rate += bench.memory_variance_rate();
  pg::PrognoserData data(model);
  uint64_t seed = 1;
  int checks = 0;
  for (auto _ : state) {
    const emaphm::workflow::RtfTrajectory tr =
        emaphm::workflow::SimulateRunToFailure(bench, seed++);
    const pg::TrackingResult t = pg::Track(model, &data, tr.series, c.tracking);
    benchmark::DoNotOptimize(t.predictions.size());
    checks = tr.checks;
  }
  state.counters["checks"] = checks;
  state.SetLabel(names[example]);
}
BENCHMARK(BM_RunToFailure24h)->DenseRange(0, 2)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
