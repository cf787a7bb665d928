// Speed of the model-based diagnosis (issue 4 targets): a 1 s window at 1 kHz estimated in at
// most 1 ms on one core, and the recursive estimator at >= 100,000 samples/s.
// Data: the quasi-static synthetic plant (synthetic_plant.h) with the simulator's default
// landing-gear parameters and sensor noise, a mild winding short and bearing wear present.
//   ./build/bench/diagnosis_bench --benchmark_min_time=1
#include <benchmark/benchmark.h>

#include "emaphm/diagnosis/diagnosis.h"
#include "emaphm/diagnosis/recursive_estimator.h"
#include "emaphm/diagnosis/synthetic_plant.h"
#include "emaphm/diagnosis/window_estimator.h"

namespace dx = emaphm::diagnosis;

namespace {

dx::SyntheticPlantOptions Plant(double duration) {
  dx::SyntheticPlantOptions o;
  o.duration = duration;
  o.kappa = [](double) { return 0.95; };
  o.friction_fraction = [](double) { return 0.02; };
  o.sensor_bias = [](double) { return 5e-4; };
  return o;
}

dx::ResidualScales Scales() {
  dx::ResidualScales s;
  s.torque = 0.01;
  s.power = 3.0;
  s.position = 1e-5;
  return s;
}

// One 1 s window (1000 samples -> 100 bins of 10 ms): binning + Ceres solve + covariance
// (autocorrelation-consistent, with the tracked driving efficiency's variance propagated, as
// in the pipeline once the tracker has identified eta_d).
// Arg 1: with the leverage floor of the covariance (estimator.leverage_correction, on in the
// bundled config).
void BM_WindowEstimate1s1kHz(benchmark::State& state) {
  const auto o = Plant(2.0);
  const auto ts = dx::GenerateSyntheticRun(o);
  const auto d = dx::ExtractSamples(ts, dx::SignalNames{}, dx::ExtractOptions{});
  dx::WindowEstimatorOptions opt;
  opt.leverage_correction = state.range(0) != 0;
  dx::EfficiencyEstimate eta;
  eta.identified = true;
  eta.value = o.model.efficiency_drive;
  eta.sigma = 0.003;
  for (auto _ : state) {
    const auto bins = dx::MakeBins(d, 500, 1500, 10, 5);
    const auto e = dx::EstimateWindow(o.model, Scales(), opt, bins, 0.0, &eta);
    benchmark::DoNotOptimize(e.value);
  }
  state.SetItemsProcessed(state.iterations() * 1000);
  state.counters["windows_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WindowEstimate1s1kHz)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The driving-efficiency tracker, one 10 ms bin per item.
void BM_EfficiencyTracker(benchmark::State& state) {
  const auto o = Plant(10.0);
  const auto ts = dx::GenerateSyntheticRun(o);
  const auto d = dx::ExtractSamples(ts, dx::SignalNames{}, dx::ExtractOptions{});
  const auto bins = dx::MakeBins(d, 0, d.size(), 10, 5);
  for (auto _ : state) {
    dx::EfficiencyTracker tr(o.model, dx::EfficiencyTrackerOptions{});
    const dx::ModelState latest = dx::NominalState(o.model);
    for (const auto& b : bins) tr.Add(b, 0.01, latest);
    benchmark::DoNotOptimize(tr.Estimate());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(bins.size()));
}
BENCHMARK(BM_EfficiencyTracker)->Unit(benchmark::kMicrosecond);

// The recursive estimator, one sample per item.
void BM_RecursiveEstimator(benchmark::State& state) {
  const auto o = Plant(10.0);
  const auto ts = dx::GenerateSyntheticRun(o);
  const auto d = dx::ExtractSamples(ts, dx::SignalNames{}, dx::ExtractOptions{});
  for (auto _ : state) {
    dx::RecursiveEstimator rls(o.model, Scales(), dx::RecursiveEstimatorOptions{});
    for (std::size_t k = 0; k < d.size(); ++k) rls.Update(d, k);
    benchmark::DoNotOptimize(rls.theta());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(d.size()));
}
BENCHMARK(BM_RecursiveEstimator)->Unit(benchmark::kMillisecond);

// The whole pipeline (windows every 0.25 s, detection, RLS) on 60 s of 1 kHz data.
void BM_DiagnoseRun60s(benchmark::State& state) {
  const auto o = Plant(60.0);
  const auto ts = dx::GenerateSyntheticRun(o);
  const auto d = dx::ExtractSamples(ts, dx::SignalNames{}, dx::ExtractOptions{});
  dx::Calibration cal;
  cal.model = o.model;
  cal.scales = Scales();
  cal.thresholds.h = {0.05, 0.01, 2e-4, 0.005, 3.0};
  const dx::DiagnosisOptions opt;
  for (auto _ : state) {
    const auto r = dx::Diagnose(d, cal, opt);
    benchmark::DoNotOptimize(r.windows.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(d.size()));
  state.counters["real_time_factor"] = benchmark::Counter(
      60.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DiagnoseRun60s)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
