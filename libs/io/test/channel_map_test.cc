#include "emaphm/io/channel_map.h"

#include <gtest/gtest.h>

#include <cmath>

namespace emaphm::io {
namespace {

template <typename F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

ChannelMap CranfieldLikeMap() {
  return ChannelMap::FromYaml(yaml::Node::LoadString(
      "time: {column: t, unit: ms}\n"
      "channels:\n"
      "  cmd.position: {column: set_point, unit: mm}\n"
      "  test.sensor.ram_position:\n"
      "    combine: {set_point: 1.0, position_error: -1.0}\n"
      "    unit: mm\n"
      "  bed.load: {column: load, unit: kgf, gain: -1}\n",
      "map.yaml"));
}

TEST(ChannelMapTest, ConvertsUnitsAndCombinesColumns) {
  const CsvTable t = CsvTable::Parse(
      "t,set_point,position_error,load\n0,20,0.5,40\n40,21,0.25,40\n", "rig.csv");
  const TimeSeries ts = ApplyChannelMap(CranfieldLikeMap(), t);
  EXPECT_DOUBLE_EQ(ts.time()[1], 0.04);
  EXPECT_DOUBLE_EQ(ts.Get("cmd.position").values[0], 0.020);
  EXPECT_EQ(ts.Get("cmd.position").unit, "m");
  // measured = set point - error: 21 - 0.25 = 20.75 mm
  EXPECT_NEAR(ts.Get("test.sensor.ram_position").values[1], 0.02075, 1e-15);
  EXPECT_NEAR(ts.Get("bed.load").values[0], -40 * 9.80665, 1e-9);
}

TEST(ChannelMapTest, MissingColumnNonMonotonicTimeAndNanAreErrors) {
  const CsvTable no_load = CsvTable::Parse("t,set_point,position_error\n0,1,0\n", "rig.csv");
  EXPECT_NE(ErrorOf([&] { (void)ApplyChannelMap(CranfieldLikeMap(), no_load); })
                .find("rig.csv:1: 'load': missing column for channel 'bed.load' (mapped at map.yaml:7:"),
            std::string::npos);
  const CsvTable back = CsvTable::Parse("t,set_point,position_error,load\n0,1,0,1\n0,1,0,1\n", "rig.csv");
  EXPECT_EQ(ErrorOf([&] { (void)ApplyChannelMap(CranfieldLikeMap(), back); }),
            "rig.csv:3: 'time': time is not strictly increasing (0 after 0)");
  const CsvTable nan = CsvTable::Parse("t,set_point,position_error,load\n0,1,0,1\n1,,0,1\n", "rig.csv");
  EXPECT_EQ(ErrorOf([&] { (void)ApplyChannelMap(CranfieldLikeMap(), nan); }),
            "rig.csv:3: 'cmd.position': NaN or empty sample");
  ApplyOptions keep;
  keep.nan_policy = NanPolicy::kKeep;
  EXPECT_TRUE(std::isnan(ApplyChannelMap(CranfieldLikeMap(), nan, keep).Get("cmd.position").values[1]));
}

TEST(ChannelMapTest, BadMapAndWrongUnitsAreErrors) {
  EXPECT_NE(ErrorOf([] {
              (void)ChannelMap::FromYaml(yaml::Node::LoadString(
                  "channels:\n  a: {column: x, unit: furlong}\n", "m.yaml"));
            }).find("m.yaml:2:24: 'channels.a.unit': unknown unit 'furlong'"),
            std::string::npos);
  TimeSeries ts;
  ts.time() = {0, 1};
  ts.Add("test.sensor.ram_position", "A", "", {0, 1});
  EXPECT_EQ(ErrorOf([&] { RequireChannel(ts, "test.sensor.ram_position", "m", "run.h5"); }),
            "run.h5: 'test.sensor.ram_position': channel is in 'A' but 'm' (or a unit of the same "
            "dimension) is required");
  ts.Add("x", "mm", "", {1000, 2000});
  RequireChannel(ts, "x", "m", "run.h5");
  EXPECT_DOUBLE_EQ(ts.Get("x").values[1], 2.0);
  EXPECT_EQ(ts.Get("x").unit, "m");
}

}  // namespace
}  // namespace emaphm::io
