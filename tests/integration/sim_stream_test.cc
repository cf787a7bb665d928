// Streaming simulation output (what `emaphm simulate -o` does): the file written while the
// simulation runs holds exactly the rows the in-memory log holds, and the run summary, being
// accumulated row by row, does not depend on whether the log is kept.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "emaphm/ema/run.h"
#include "emaphm/ema/scenario.h"
#include "emaphm/io/csv.h"
#include "emaphm/io/hdf5.h"
#include "stream_output.h"

namespace {

namespace fs = std::filesystem;
using namespace emaphm;

ema::Scenario Short(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> sets = {"duration=0.5"};
  sets.insert(sets.end(), extra.begin(), extra.end());
  return ema::LoadScenarioFile(std::string(EMAPHM_SOURCE_DIR) + "/examples/scenarios/sine-load-step.yaml",
                               sets);
}

std::string Temp(const std::string& name) {
  return (fs::temp_directory_path() / ("emaphm_stream_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

void ExpectSameSummary(const ema::RunSummary& a, const ema::RunSummary& b) {
  auto same = [](double x, double y) { return (std::isnan(x) && std::isnan(y)) || x == y; };
  EXPECT_TRUE(same(a.max_tracking_error, b.max_tracking_error));
  EXPECT_TRUE(same(a.rms_tracking_error, b.rms_tracking_error));
  EXPECT_TRUE(same(a.peak_phase_current, b.peak_phase_current));
  EXPECT_TRUE(same(a.rms_phase_current, b.rms_phase_current));
  EXPECT_TRUE(same(a.peak_winding_temperature, b.peak_winding_temperature));
  EXPECT_TRUE(same(a.peak_surface_temperature, b.peak_surface_temperature));
  EXPECT_TRUE(same(a.time_at_current_limit, b.time_at_current_limit));
  EXPECT_TRUE(same(a.max_load_error, b.max_load_error));
  EXPECT_TRUE(same(a.peak_load_force, b.peak_load_force));
  EXPECT_TRUE(same(a.electrical_energy, b.electrical_energy));
  EXPECT_TRUE(same(a.copper_energy, b.copper_energy));
  EXPECT_TRUE(same(a.final_ram_position, b.final_ram_position));
  EXPECT_EQ(a.sim.log_samples, b.sim.log_samples);
}

TEST(SimStream, StreamedFileEqualsTheInMemoryLogAndSummaryIsUnchanged) {
  const ema::Scenario s = Short();
  const ema::RunResult kept = ema::RunScenario(s);
  ASSERT_TRUE(kept.summary.sim.ok());
  ASSERT_EQ(kept.series.size(), 501u);
  // The summary is computed from the rows: check one figure by hand from the kept series.
  const auto& cmd = kept.series.Get("cmd.position").values;
  const auto& pos = kept.series.Get("test.ram.position").values;
  double mx = 0.0;
  for (std::size_t i = 0; i < cmd.size(); ++i) mx = std::max(mx, std::fabs(cmd[i] - pos[i]));
  EXPECT_EQ(kept.summary.max_tracking_error, mx);

  for (const char* format : {"hdf5", "csv"}) {
    SCOPED_TRACE(format);
    const auto path = Temp(std::string("run.") + format);
    cli::StreamingOutput out(path, format, s.channel_patterns, ema::ScenarioMetadata(s), 501);
    ema::RunOptions o;
    o.keep_series = false;
    o.observer = &out;
    const ema::RunResult streamed = ema::RunScenario(s, {}, o);
    ASSERT_TRUE(streamed.summary.sim.ok());
    EXPECT_EQ(streamed.series.size(), 0u);
    ExpectSameSummary(kept.summary, streamed.summary);
    EXPECT_FALSE(fs::exists(path));
    out.Commit();
    const TimeSeries back = std::string(format) == "hdf5" ? io::ReadTimeSeriesHdf5(path)
                                                          : io::ReadTimeSeriesCsv(path);
    ASSERT_EQ(back.size(), kept.series.size());
    EXPECT_EQ(back.time(), kept.series.time());
    ASSERT_EQ(back.channel_count(), kept.series.channel_count());
    for (const auto& c : kept.series.channels()) {
      const Channel* b = back.Find(c.name);
      ASSERT_NE(b, nullptr) << c.name;
      EXPECT_EQ(b->unit, c.unit) << c.name;
      EXPECT_EQ(b->values, c.values) << c.name;  // exact: HDF5 float64 and shortest round-trip CSV
    }
    EXPECT_EQ(back.metadata().at("seed"), kept.series.metadata().at("seed"));
    fs::remove(path);
  }
}

TEST(SimStream, ChannelPatternsSelectTheStreamedChannels) {
  const ema::Scenario s = Short();
  const auto path = Temp("selected.h5");
  cli::StreamingOutput out(path, "hdf5", {"test.sensor.*", "cmd.position"},
                           ema::ScenarioMetadata(s), 501);
  ema::RunOptions o;
  o.keep_series = false;
  o.observer = &out;
  ASSERT_TRUE(ema::RunScenario(s, {}, o).summary.sim.ok());
  out.Commit();
  const TimeSeries back = io::ReadTimeSeriesHdf5(path);
  EXPECT_EQ(back.size(), 501u);
  EXPECT_NE(back.Find("cmd.position"), nullptr);
  EXPECT_NE(back.Find("test.sensor.ram_position"), nullptr);
  EXPECT_EQ(back.Find("test.motor.speed"), nullptr);
  EXPECT_EQ(back.Find("load.sensor.ram_position"), nullptr);
  for (const auto& c : back.channels()) {
    EXPECT_TRUE(c.name == "cmd.position" || c.name.rfind("test.sensor.", 0) == 0) << c.name;
  }
  fs::remove(path);
}

}  // namespace
