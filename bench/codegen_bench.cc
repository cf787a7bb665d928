// The on-board monitor per sample (issue 16): the generated C (emaphm codegen monitor on the
// bundled config, compiled into this program with -O2 -ffp-contract=off) and the library's
// diagnosis::OnboardMonitor side by side, on 10 s of the winding-short scenario (simulated once
// at start-up). Target: <= 2 us per sample. With EMAPHM_CODEGEN_DUMP=FILE the samples are also
// written in replay_main.c's input format (for callgrind, bench/codegen_embedded.sh).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "emaphm/codegen/monitor_codegen.h"
#include "emaphm/diagnosis/config.h"
#include "emaphm/diagnosis/onboard_monitor.h"
#include "emaphm/workflow/campaign.h"

extern "C" {
#include "monitor.h"
}

namespace {

namespace dx = emaphm::diagnosis;
const std::string kSrc = EMAPHM_SOURCE_DIR;
const std::string kConfig = kSrc + "/examples/diagnosis/landing-gear.yaml";

const std::vector<emaphm_monitor_sample>& Samples() {
  static const std::vector<emaphm_monitor_sample> samples = [] {
    emaphm::workflow::CampaignOptions o;
    o.scenario = kSrc + "/examples/diagnosis/scenarios/winding-short.yaml";
    o.overrides = {"duration=10"};
    const auto ts = emaphm::workflow::ScenarioFileSimulator(o)(emaphm::workflow::DrawUnits(o)[0]);
    const dx::SignalNames n = dx::LoadDiagnosisConfig(kConfig).options.signals;
    auto col = [&](const std::string& name) { return &ts.Find(name)->values; };
    const auto* lim = ts.Find(n.current_limited);
    std::vector<emaphm_monitor_sample> out(ts.size());
    for (std::size_t k = 0; k < ts.size(); ++k) {
      emaphm_monitor_sample& s = out[k];
      s.t = ts.time()[k];
      s.ram_position = (*col(n.ram_position))[k];
      s.motor_angle = (*col(n.motor_angle))[k];
      for (int p = 0; p < 3; ++p) s.phase_current[p] = (*col(n.phase_current[p]))[k];
      s.bus_voltage = (*col(n.bus_voltage))[k];
      s.bus_current = (*col(n.bus_current))[k];
      s.winding_temperature = (*col(n.winding_temperature))[k];
      s.load_force = (*col(n.load_force))[k];
      s.current_command = (*col(n.current_command))[k];
      s.current_limited = lim != nullptr ? lim->values[k] : 0.0;
    }
    if (const char* dump = std::getenv("EMAPHM_CODEGEN_DUMP")) {
      if (FILE* f = std::fopen(dump, "wb")) {
        for (const auto& s : out) {
          const double v[12] = {s.t,
                                s.ram_position,
                                s.motor_angle,
                                s.phase_current[0],
                                s.phase_current[1],
                                s.phase_current[2],
                                s.bus_voltage,
                                s.bus_current,
                                s.winding_temperature,
                                s.load_force,
                                s.current_command,
                                s.current_limited};
          std::fwrite(v, sizeof v[0], 12, f);
        }
        std::fclose(f);
      }
    }
    return out;
  }();
  return samples;
}

void BM_GeneratedC(benchmark::State& state) {
  const auto& samples = Samples();
  emaphm_monitor_state s;
  for (auto _ : state) {
    emaphm_monitor_init(&s);
    for (const auto& x : samples) benchmark::DoNotOptimize(emaphm_monitor_step(&s, &x));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(samples.size()));
  state.counters["ns_per_sample"] =
      benchmark::Counter(static_cast<double>(state.iterations() * samples.size()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_GeneratedC)->Unit(benchmark::kMillisecond);

void BM_LibraryOnboardMonitor(benchmark::State& state) {
  const auto& samples = Samples();
  const dx::OnboardModel model = emaphm::codegen::LoadMonitorModel(kConfig, 1000.0);
  for (auto _ : state) {
    dx::OnboardMonitor mon(model);
    for (const auto& x : samples) {
      dx::MonitorSample s;
      s.t = x.t;
      s.ram_position = x.ram_position;
      s.motor_angle = x.motor_angle;
      s.phase_current = {x.phase_current[0], x.phase_current[1], x.phase_current[2]};
      s.bus_voltage = x.bus_voltage;
      s.bus_current = x.bus_current;
      s.winding_temperature = x.winding_temperature;
      s.load_force = x.load_force;
      s.current_command = x.current_command;
      s.current_limited = x.current_limited;
      benchmark::DoNotOptimize(&mon.Step(s));
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(samples.size()));
  state.counters["ns_per_sample"] =
      benchmark::Counter(static_cast<double>(state.iterations() * samples.size()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_LibraryOnboardMonitor)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
