// Output-writing cost: a 60 s run logged at 1 kHz with 30 channels (the default simulate
// output size), written as HDF5 and as CSV.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "emaphm/io/csv.h"
#include "emaphm/io/hdf5.h"

namespace {

emaphm::TimeSeries MakeRun(int samples, int channels) {
  emaphm::TimeSeries ts;
  for (int i = 0; i < samples; ++i) ts.time().push_back(i * 1e-3);
  for (int c = 0; c < channels; ++c) {
    std::vector<double> v(static_cast<std::size_t>(samples));
    for (int i = 0; i < samples; ++i) v[static_cast<std::size_t>(i)] = std::sin(1e-3 * i * (c + 1));
    ts.Add("channel_" + std::to_string(c), "1", "", std::move(v));
  }
  return ts;
}

void BM_WriteHdf5(benchmark::State& state) {
  const auto ts = MakeRun(static_cast<int>(state.range(0)), 30);
  const auto path = (std::filesystem::temp_directory_path() / "emaphm_bench.h5").string();
  for (auto _ : state) emaphm::io::WriteTimeSeriesHdf5(path, ts);
  state.SetBytesProcessed(state.iterations() * state.range(0) * 31 * 8);
  std::filesystem::remove(path);
}
BENCHMARK(BM_WriteHdf5)->Arg(60000)->Unit(benchmark::kMillisecond);

void BM_WriteCsv(benchmark::State& state) {
  const auto ts = MakeRun(static_cast<int>(state.range(0)), 30);
  const auto path = (std::filesystem::temp_directory_path() / "emaphm_bench.csv").string();
  for (auto _ : state) emaphm::io::WriteTimeSeriesCsv(path, ts);
  state.SetBytesProcessed(state.iterations() * state.range(0) * 31 * 8);
  std::filesystem::remove(path);
}
BENCHMARK(BM_WriteCsv)->Arg(60000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
