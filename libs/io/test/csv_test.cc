#include "emaphm/io/csv.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "emaphm/core/error.h"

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

TEST(CsvTableTest, ParsesQuotedFieldsCommentsAndPositions) {
  const CsvTable t = CsvTable::Parse("# rig A\nname,value\n\"a,b\",1.5\n\"say \"\"hi\"\"\",-2e3\n",
                                     "x.csv");
  ASSERT_EQ(t.rows(), 2u);
  EXPECT_EQ(t.comments()[0], "rig A");
  EXPECT_EQ(t.Cell(0, 0), "a,b");
  EXPECT_EQ(t.Cell(1, 0), "say \"hi\"");
  EXPECT_DOUBLE_EQ(t.Number(1, 1), -2000.0);
  EXPECT_EQ(t.line_of_row(1), 4);
  EXPECT_EQ(t.column_of_cell(0, 1), 7);
}

TEST(CsvTableTest, ErrorsNameFileLineAndColumn) {
  EXPECT_EQ(ErrorOf([] { (void)CsvTable::Parse("a,b\n1,2\n3\n", "x.csv"); }),
            "x.csv:3: row has 1 fields but the header has 2");
  const CsvTable t = CsvTable::Parse("a,b\n1,2\n3,x4\n", "x.csv");
  EXPECT_EQ(ErrorOf([&] { (void)t.NumericColumn("b"); }), "x.csv:3:3: 'b': expected a number, got 'x4'");
  EXPECT_EQ(ErrorOf([&] { (void)t.RequireColumn("current"); }), "x.csv:1: 'current': missing column");
  EXPECT_NE(ErrorOf([] { (void)CsvTable::Parse("a\n\"open\n", "x.csv"); }).find("unterminated"),
            std::string::npos);
}

TEST(CsvTimeSeriesTest, RoundTripsExactly) {
  TimeSeries ts;
  ts.time() = {0.0, 1e-4, 2e-4};
  ts.Add("test.sensor.ram_position", "m", "", {0.1, 1.0 / 3.0, -2.5e-7});
  ts.metadata()["seed"] = "42";
  const auto path = (std::filesystem::temp_directory_path() / "emaphm_csv_roundtrip.csv").string();
  WriteTimeSeriesCsv(path, ts);
  const TimeSeries back = ReadTimeSeriesCsv(path);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back.time(), ts.time());
  EXPECT_EQ(back.Get("test.sensor.ram_position").values, ts.channels()[0].values);
  EXPECT_EQ(back.Get("test.sensor.ram_position").unit, "m");
  EXPECT_EQ(back.metadata().at("seed"), "42");
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace emaphm::io
