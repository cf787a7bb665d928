// Streaming writers: rows appended one at a time (several blocks and a partial last block) give
// the same data as the whole-series writers, nothing appears before Commit(), and the same rows
// give the same bytes.
#include "emaphm/io/time_series_writer.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "emaphm/io/csv.h"
#include "emaphm/io/hdf5.h"

namespace emaphm::io {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string TempPath(const std::string& name) {
  return (fs::temp_directory_path() /
          ("emaphm_writer_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

// 1003 rows: with 64-row blocks that is 15 full blocks and a partial one of 43.
TimeSeries Sample() {
  TimeSeries ts;
  std::vector<double> a, b;
  for (int i = 0; i < 1003; ++i) {
    ts.time().push_back(i * 1e-3);
    a.push_back(std::sin(i * 0.01));
    b.push_back(-1.0 / (i + 1.0));
  }
  ts.Add("test.sensor.phase_a_current", "A", "phase A current", a);
  ts.Add("cmd.position", "m", "", b);
  ts.metadata()["seed"] = "7";
  ts.metadata()["scenario.name"] = "writer test";
  return ts;
}

std::vector<ChannelSpec> Specs(const TimeSeries& ts) {
  std::vector<ChannelSpec> specs;
  for (const auto& c : ts.channels()) specs.push_back({c.name, c.unit, c.description});
  return specs;
}

void StreamRows(TimeSeriesWriter& w, const TimeSeries& ts) {
  std::vector<double> row(ts.channel_count());
  for (std::size_t i = 0; i < ts.size(); ++i) {
    for (std::size_t c = 0; c < ts.channel_count(); ++c) row[c] = ts.channels()[c].values[i];
    w.AppendRow(ts.time()[i], row.data());
  }
}

TEST(TimeSeriesWriterTest, StreamedHdf5ReadsBackExactly) {
  const TimeSeries ts = Sample();
  const auto path = TempPath("stream.h5");
  WriterOptions o;
  o.block_rows = 64;
  o.expected_rows = ts.size();
  auto w = OpenHdf5Writer(path, Specs(ts), ts.metadata(), o);
  StreamRows(*w, ts);
  EXPECT_EQ(w->rows(), 1003u);
  EXPECT_FALSE(fs::exists(path)) << "the file must not appear before Commit()";
  w->Commit();
  const TimeSeries back = ReadTimeSeriesHdf5(path);
  ASSERT_EQ(back.size(), ts.size());
  EXPECT_EQ(back.time(), ts.time());
  ASSERT_EQ(back.channel_count(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    EXPECT_EQ(back.channels()[c].name, ts.channels()[c].name);
    EXPECT_EQ(back.channels()[c].unit, ts.channels()[c].unit);
    EXPECT_EQ(back.channels()[c].values, ts.channels()[c].values);
  }
  EXPECT_EQ(back.channels()[0].description, "phase A current");
  EXPECT_EQ(back.metadata().at("scenario.name"), "writer test");
  fs::remove(path);
}

TEST(TimeSeriesWriterTest, SameRowsGiveSameBytes) {
  const TimeSeries ts = Sample();
  std::string bytes[2];
  for (int k = 0; k < 2; ++k) {
    const auto path = TempPath("same" + std::to_string(k) + ".h5");
    WriterOptions o;
    o.block_rows = 64;
    auto w = OpenHdf5Writer(path, Specs(ts), ts.metadata(), o);
    StreamRows(*w, ts);
    w->Commit();
    bytes[k] = Slurp(path);
    fs::remove(path);
  }
  EXPECT_FALSE(bytes[0].empty());
  EXPECT_EQ(bytes[0], bytes[1]);
}

TEST(TimeSeriesWriterTest, UncommittedWritersLeaveNothing) {
  const TimeSeries ts = Sample();
  const auto h5 = TempPath("abandoned.h5");
  const auto csv = TempPath("abandoned.csv");
  {
    auto a = OpenHdf5Writer(h5, Specs(ts), ts.metadata());
    auto b = OpenCsvWriter(csv, Specs(ts), ts.metadata());
    StreamRows(*a, ts);
    StreamRows(*b, ts);
  }  // destroyed without Commit(), as when a run fails
  EXPECT_FALSE(fs::exists(h5));
  EXPECT_FALSE(fs::exists(csv));
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path())) {
    EXPECT_EQ(e.path().filename().string().find("abandoned"), std::string::npos)
        << "temporary file left behind: " << e.path();
  }
}

TEST(TimeSeriesWriterTest, StreamedCsvIsByteIdenticalToTheWholeSeriesFormat) {
  const TimeSeries ts = Sample();
  const auto path = TempPath("stream.csv");
  WriterOptions o;
  o.block_rows = 64;
  auto w = OpenCsvWriter(path, Specs(ts), ts.metadata(), o);
  StreamRows(*w, ts);
  w->Commit();
  EXPECT_EQ(Slurp(path), FormatTimeSeriesCsv(ts));
  const TimeSeries back = ReadTimeSeriesCsv(path);
  EXPECT_EQ(back.Get("cmd.position").values, ts.Get("cmd.position").values);
  fs::remove(path);
}

}  // namespace
}  // namespace emaphm::io
