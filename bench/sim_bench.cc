// Simulation performance (issue 2, "Performance"):
//  * full-fidelity two-EMA test bed at the 10 kHz current-loop step, 60 simulated seconds,
//    including writing the default 1 kHz log to HDF5: target < 0.6 s (real-time factor >= 100);
//  * reduced fidelity (quasi-static electrics, rigid drivetrain, 2 kHz step): target real-time
//    factor >= 5000;
//  * one derivative evaluation of the whole bed (the RK4 inner cost, 4 per step).
//
//   ninja -C build-sim sim_bench && build-sim/bench/sim_bench
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

#include "emaphm/ema/run.h"
#include "emaphm/ema/scenario.h"
#include "emaphm/ema/test_bed.h"
#include "emaphm/io/hdf5.h"

namespace {

using namespace emaphm;

ema::Scenario Landing(const std::vector<std::string>& sets) {
  return ema::LoadScenarioFile(std::string(EMAPHM_SOURCE_DIR) +
                                   "/examples/scenarios/landing-gear.yaml",
                               sets);
}

void RunAndReport(benchmark::State& state, const ema::Scenario& s, bool write) {
  const std::string out = "/tmp/emaphm_sim_bench.h5";
  double simulated = 0.0;
  for (auto _ : state) {
    auto result = ema::RunScenario(s);
    if (!result.summary.sim.ok()) state.SkipWithError(result.summary.sim.message.c_str());
    if (write) io::WriteTimeSeriesHdf5(out, result.series);
    simulated += result.summary.sim.end_time;
    benchmark::DoNotOptimize(result.series.size());
  }
  std::remove(out.c_str());
  state.counters["simulated_s"] = benchmark::Counter(simulated);
  state.counters["real_time_factor"] =
      benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}

void BM_FullBed60sWithHdf5(benchmark::State& state) {
  RunAndReport(state, Landing({"duration=60"}), true);
}
BENCHMARK(BM_FullBed60sWithHdf5)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

void BM_FullBed60sNoOutput(benchmark::State& state) {
  RunAndReport(state, Landing({"duration=60"}), false);
}
BENCHMARK(BM_FullBed60sNoOutput)->Unit(benchmark::kMillisecond)->Iterations(3)->UseRealTime();

void BM_ReducedBed60s(benchmark::State& state) {
  RunAndReport(state, Landing({"duration=60", "fidelity=reduced", "solver.step=2e-3",
                               "logging.rate=100"}),
               false);
}
BENCHMARK(BM_ReducedBed60s)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();

void BM_ReducedBed60sWithHdf5At100Hz(benchmark::State& state) {
  RunAndReport(state, Landing({"duration=60", "fidelity=reduced", "solver.step=2e-3",
                               "logging.rate=100"}),
               true);
}
BENCHMARK(BM_ReducedBed60sWithHdf5At100Hz)->Unit(benchmark::kMillisecond)->Iterations(5)->UseRealTime();

void BM_FullBedDerivative(benchmark::State& state) {
  const auto s = Landing({"duration=1"});
  ema::TestBed bed(s.bed, s.params);
  auto context = bed.CreateDefaultContext();
  std::vector<double> x = context->continuous_state();
  x[ema::kOmega] = 200.0;
  x[ema::kIa] = 2.0;
  x[ema::kIb] = -2.0;
  std::vector<double> xdot(x.size());
  for (auto _ : state) {
    bed.CalcDerivativesUnchecked(*context, 0.0, x.data(), xdot.data());
    benchmark::DoNotOptimize(xdot.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_FullBedDerivative);

}  // namespace

BENCHMARK_MAIN();
