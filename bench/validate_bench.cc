// Cost of `emaphm validate cranfield` on the shipped data set (13 files, 1360 cycles, runs 1-7):
// the whole command (import, segmentation, features, 7-fold leave-one-run-out with inner
// leave-one-run-out thresholds, isolation, JSON), and its stages separately.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "commands.h"
#include "emaphm/io/cranfield_import.h"
#include "emaphm/validation/rig_validation.h"

namespace {

const std::string kData = EMAPHM_SHARED_DIR "/data/cranfield-linear-actuator";

void BM_ValidateCommand(benchmark::State& state) {
  const std::vector<std::string> args{"emaphm", "validate", "cranfield", "--train",
                                      kData,    "--json",   "/dev/null", "-q"};
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  for (auto _ : state) {
    benchmark::DoNotOptimize(emaphm::cli::RunCli(int(argv.size()), argv.data()));
  }
}
BENCHMARK(BM_ValidateCommand)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_ImportAndFeatures(benchmark::State& state) {
  std::size_t cycles = 0;
  for (auto _ : state) {
    std::vector<emaphm::validation::CycleRecord> records;
    for (const std::string& path : emaphm::io::ListCranfieldFiles(kData)) {
      for (const auto& ts : emaphm::io::ReadCranfieldFile(path).cycles) {
        records.push_back(
            emaphm::validation::MakeCycleRecord(emaphm::validation::RigCycleFromTimeSeries(ts)));
      }
    }
    cycles = records.size();
    benchmark::DoNotOptimize(records.data());
  }
  state.counters["cycles"] = double(cycles);
}
BENCHMARK(BM_ImportAndFeatures)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_LeaveOneRunOutProtocol(benchmark::State& state) {
  std::vector<emaphm::validation::CycleRecord> records;
  for (const std::string& path : emaphm::io::ListCranfieldFiles(kData)) {
    for (const auto& ts : emaphm::io::ReadCranfieldFile(path).cycles) {
      records.push_back(
          emaphm::validation::MakeCycleRecord(emaphm::validation::RigCycleFromTimeSeries(ts)));
    }
  }
  for (auto _ : state) {
    const auto report = emaphm::validation::RunRigValidation(records, {});
    benchmark::DoNotOptimize(report.monitors.data());
  }
}
BENCHMARK(BM_LeaveOneRunOutProtocol)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
