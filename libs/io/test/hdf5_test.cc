#include "emaphm/io/hdf5.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "emaphm/core/error.h"

namespace emaphm::io {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TimeSeries Sample() {
  TimeSeries ts;
  for (int i = 0; i < 1000; ++i) ts.time().push_back(i * 1e-3);
  std::vector<double> a, b;
  for (int i = 0; i < 1000; ++i) {
    a.push_back(std::sin(i * 0.01));
    b.push_back(i * 1e-5);
  }
  ts.Add("test.sensor.phase_a_current", "A", "phase A current", a);
  ts.Add("cmd.position", "m", "", b);
  ts.metadata()["seed"] = "7";
  ts.metadata()["parameters"] = std::string(100000, 'x');  // larger than an HDF5 attribute may be
  return ts;
}

TEST(Hdf5Test, RoundTripsDataUnitsOrderAndMetadata) {
  const auto path = (fs::temp_directory_path() / "emaphm_h5_roundtrip.h5").string();
  const TimeSeries ts = Sample();
  WriteTimeSeriesHdf5(path, ts);
  EXPECT_TRUE(IsHdf5File(path));
  const TimeSeries back = ReadTimeSeriesHdf5(path);
  EXPECT_EQ(back.time(), ts.time());
  ASSERT_EQ(back.channel_count(), 2u);
  EXPECT_EQ(back.channels()[0].name, "test.sensor.phase_a_current");
  EXPECT_EQ(back.channels()[0].unit, "A");
  EXPECT_EQ(back.channels()[0].description, "phase A current");
  EXPECT_EQ(back.channels()[0].values, ts.channels()[0].values);
  EXPECT_EQ(back.channels()[1].name, "cmd.position");
  EXPECT_EQ(back.metadata().at("seed"), "7");
  EXPECT_EQ(back.metadata().at("parameters").size(), 100000u);
  fs::remove(path);
}

TEST(Hdf5Test, SameDataGivesSameBytes) {
  const auto p1 = (fs::temp_directory_path() / "emaphm_h5_det1.h5").string();
  const auto p2 = (fs::temp_directory_path() / "emaphm_h5_det2.h5").string();
  WriteTimeSeriesHdf5(p1, Sample());
  WriteTimeSeriesHdf5(p2, Sample());
  EXPECT_EQ(Slurp(p1), Slurp(p2));
  fs::remove(p1);
  fs::remove(p2);
}

TEST(Hdf5Test, NonHdf5FileIsInputError) {
  const auto p = (fs::temp_directory_path() / "emaphm_not.h5").string();
  std::ofstream(p) << "time,a\n0,1\n";
  EXPECT_THROW((void)ReadTimeSeriesHdf5(p), InputError);
  fs::remove(p);
}

}  // namespace
}  // namespace emaphm::io
