// The library side of the Python overhead benchmark (bench/python-overhead.sh): what
// emaphm.simulate("examples/scenarios/landing-gear.yaml", {"duration": 60}) does, in C++ only:
// load the scenario with the override, simulate 60 s of the full-fidelity two-EMA bed and keep
// every logged channel (58 at 1 kHz) in memory.
#include <benchmark/benchmark.h>

#include "emaphm/ema/run.h"
#include "emaphm/ema/scenario.h"

namespace {

void BM_LibrarySimulate60sInMemory(benchmark::State& state) {
  const std::string path = EMAPHM_SOURCE_DIR "/examples/scenarios/landing-gear.yaml";
  for (auto _ : state) {
    const emaphm::ema::Scenario s = emaphm::ema::LoadScenarioFile(path, {"duration=60"});
    emaphm::ema::RunOptions options;
    options.keep_series = true;
    auto result = emaphm::ema::RunScenario(s, {}, options);
    if (!result.summary.sim.ok()) state.SkipWithError(result.summary.sim.message.c_str());
    benchmark::DoNotOptimize(result.series.channels().data());
  }
}
BENCHMARK(BM_LibrarySimulate60sInMemory)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
