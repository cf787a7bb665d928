// Fault-insertion campaign benchmarks (BENCHMARKS.md, "Campaigns"):
//   BM_CampaignOverhead   scheduling and store cost per run: every run's simulation step returns
//                         at once (a stub), so what is timed is planning the run, the thread
//                         pool, scoring and one SQLite transaction per run
//   BM_CampaignThroughput/threads   real runs (full fidelity, 5 s simulated, diagnosed), 1 and
//                         2 threads side by side; runs per second in items_per_second
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "emaphm/workflow/campaign_run.h"

namespace {

namespace fs = std::filesystem;
namespace wf = emaphm::workflow;

std::string WriteSpec(const std::string& name, const std::string& extra) {
  const std::string src = EMAPHM_SOURCE_DIR;
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << "model: " << src << "/examples/models/ema-generic.yaml\n"
                   << "diagnosis: " << src << "/examples/diagnosis/landing-gear.yaml\n"
                   << "scenario: " << src << "/examples/diagnosis/scenarios/healthy.yaml\n"
                   << "onset: {time: 2.5}\nduration: 5\nseed: 1\n"
                   << "dispersion: {test.motor.resistance: 0.03}\n"
                   << "diagnosis_outputs:\n"
                   << "  winding_short: {failure_modes: [motor.winding_short]}\n"
                   << "  bearing_wear: {failure_modes: [motor.bearing_wear]}\n"
                   << "  position_sensor: {failure_modes: [lvdt.bias]}\n"
                   << extra;
  return p.string();
}

void BM_CampaignOverhead(benchmark::State& state) {
  const wf::CampaignSpec spec = wf::LoadCampaignSpec(WriteSpec(
      "emaphm_bench_overhead.yaml",
      "failure_modes: all\nlevels: 20\nhealthy: {runs: 20}\n"));
  const std::string store = (fs::temp_directory_path() / "emaphm_bench_overhead.sqlite").string();
  wf::CampaignRunOptions o;
  o.threads = static_cast<int>(state.range(0));
  o.simulate = [](const wf::PlannedRun&, const emaphm::ema::RunSetup&,
                  const emaphm::ema::ScenarioRunner&, const std::function<void(double)>&) {
    emaphm::ema::RunResult r;  // a run that "diverges" at once: no simulation, no diagnosis
    r.summary.sim.termination = emaphm::sim::Termination::kNonFinite;
    return r;
  };
  int64_t runs = 0;
  for (auto _ : state) runs += wf::RunFaultCampaign(spec, store, o).ran;
  state.SetItemsProcessed(runs);  // per-run overhead = 1 / items_per_second
  fs::remove(store);
}
BENCHMARK(BM_CampaignOverhead)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CampaignThroughput(benchmark::State& state) {
  const wf::CampaignSpec spec = wf::LoadCampaignSpec(WriteSpec(
      "emaphm_bench_throughput.yaml",
      "failure_modes: [motor.winding_short, motor.bearing_wear, lvdt.bias]\nlevels: 2\n"
      "healthy: {runs: 2}\nfidelity: full\n"));
  const std::string store =
      (fs::temp_directory_path() / "emaphm_bench_throughput.sqlite").string();
  wf::CampaignRunOptions o;
  o.threads = static_cast<int>(state.range(0));
  int64_t runs = 0;
  for (auto _ : state) runs += wf::RunFaultCampaign(spec, store, o).ran;
  state.SetItemsProcessed(runs);
  fs::remove(store);
}
BENCHMARK(BM_CampaignThroughput)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
