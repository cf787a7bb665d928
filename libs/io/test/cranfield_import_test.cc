// The Cranfield importer on the shipped files (cycle counts per file and per load, SI units)
// and on malformed inputs.
#include "emaphm/io/cranfield_import.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include <gtest/gtest.h>
#include <unistd.h>

#include "emaphm/core/error.h"

namespace emaphm::io {
namespace {

const std::string kData = EMAPHM_SHARED_DIR "/data/cranfield-linear-actuator";

std::map<std::pair<long, int>, int> CountByLoadAndRun(const RecordedCyclesFile& f) {
  std::map<std::pair<long, int>, int> n;
  for (const TimeSeries& ts : f.cycles) {
    const long kgf = std::lround(ts.Get("cmd.load").values[0] / 9.80665);
    n[{kgf, std::stoi(ts.metadata().at("run"))}]++;
  }
  return n;
}

// README: 7 runs x 3 loads x 5 cycles = 105 cycles of 324 samples per file.
TEST(CranfieldImport, NormalFileCycleCountsAndUnits) {
  const RecordedCyclesFile f = ReadCranfieldFile(kData + "/normal.csv");
  EXPECT_EQ(f.condition, "normal");
  ASSERT_EQ(f.cycles.size(), 105u);
  const auto n = CountByLoadAndRun(f);
  EXPECT_EQ(n.size(), 21u);
  for (const auto& [key, count] : n) {
    EXPECT_TRUE(key.first == 20 || key.first == 40 || key.first == -40) << key.first;
    EXPECT_EQ(count, 5) << key.first << " kgf run " << key.second;
  }
  const TimeSeries& c = f.cycles.front();
  EXPECT_EQ(c.size(), 324u);
  EXPECT_EQ(c.metadata().at("first_line"), "2");
  EXPECT_EQ(c.metadata().at("cycle"), "1");
  EXPECT_EQ(c.metadata().at("fault_stage"), "0");
  // First row: set_point 20.96 mm, position_error 0.82304 mm, current 0.384... A, 20 kgf.
  EXPECT_DOUBLE_EQ(c.Get("cmd.position").values[0], 20.96e-3);
  EXPECT_NEAR(c.Get("test.sensor.ram_position").values[0], (20.96 - 0.82304) * 1e-3, 1e-15);
  EXPECT_NEAR(c.Get("test.sensor.bus_current").values[0], 0.38447459110169446, 1e-15);
  EXPECT_NEAR(c.Get("cmd.load").values[0], 20 * 9.80665, 1e-12);
  EXPECT_EQ(c.Get("cmd.load").unit, "N");
  EXPECT_NEAR(c.time()[323], 323 * 0.04, 1e-9);
  // The second cycle starts after the first one's 324 rows.
  EXPECT_EQ(f.cycles[1].metadata().at("first_line"), "326");
}

// backlash1 lacks one 40 kgf test (5 cycles of one run): 100 cycles, 30 at 40 kgf.
TEST(CranfieldImport, Backlash1LacksOne40kgfTest) {
  const RecordedCyclesFile f = ReadCranfieldFile(kData + "/backlash1.csv");
  EXPECT_EQ(f.cycles.size(), 100u);
  std::map<long, int> per_load;
  for (const auto& [key, count] : CountByLoadAndRun(f)) per_load[key.first] += count;
  EXPECT_EQ(per_load[20], 35);
  EXPECT_EQ(per_load[-40], 35);
  EXPECT_EQ(per_load[40], 30);
}

TEST(CranfieldImport, EveryShippedFileHas105CyclesExceptBacklash1) {
  const auto files = ListCranfieldFiles(kData);
  EXPECT_EQ(files.size(), 13u);
  for (const std::string& path : files) {
    const RecordedCyclesFile f = ReadCranfieldFile(path);
    EXPECT_EQ(f.cycles.size(), f.condition == "backlash1" ? 100u : 105u) << path;
    for (const TimeSeries& ts : f.cycles) EXPECT_EQ(ts.size(), 324u) << path;
  }
}

class BadFile : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    // One directory per test and process: ctest runs these tests in parallel, each writing its
    // own "normal.csv".
    const auto dir = std::filesystem::temp_directory_path() /
                     ("emaphm_cranfield_import_test_" + std::to_string(::getpid()) + "_" +
                      ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir);
    const std::string path = (dir / name).string();
    std::ofstream(path) << text;
    return path;
  }
  static std::string Message(const std::string& path) {
    try {
      (void)ReadCranfieldFile(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
};

constexpr const char* kHeader = "set_point,position_error,current,profile,load,run,fault_type,group,time\n";

TEST_F(BadFile, MalformedNumberNamesFileLineAndColumn) {
  const std::string p = Write("normal.csv", std::string(kHeader) +
                                                "20.9,0.8,0.38,trap,20,1,0,1,0\n"
                                                "21.9,abc,0.38,trap,20,1,0,1,0.04\n");
  const std::string m = Message(p);
  EXPECT_NE(m.find("normal.csv:3:"), std::string::npos) << m;
  EXPECT_NE(m.find("position_error"), std::string::npos) << m;
}

TEST_F(BadFile, MissingColumnIsNamed) {
  const std::string p = Write("normal.csv", "set_point,position_error,profile,load,run,fault_type,group,time\n"
                                            "20.9,0.8,trap,20,1,0,1,0\n");
  const std::string m = Message(p);
  EXPECT_NE(m.find("current"), std::string::npos) << m;
  EXPECT_NE(m.find("missing column"), std::string::npos) << m;
}

TEST_F(BadFile, RowWithTooFewFieldsAndReappearingGroup) {
  const std::string short_row =
      Write("normal.csv", std::string(kHeader) + "20.9,0.8,0.38,trap,20,1,0,1,0\n21.9,0.8,0.38,trap\n");
  EXPECT_NE(Message(short_row).find("normal.csv:3"), std::string::npos) << Message(short_row);
  const std::string regroup = Write("normal.csv", std::string(kHeader) +
                                                      "20.9,0.8,0.38,trap,20,1,0,1,0\n"
                                                      "20.9,0.8,0.38,trap,20,1,0,2,0\n"
                                                      "20.9,0.8,0.38,trap,20,1,0,1,0\n");
  const std::string m = Message(regroup);
  EXPECT_NE(m.find("normal.csv:4"), std::string::npos) << m;
  EXPECT_NE(m.find("reappears"), std::string::npos) << m;
  const std::string run_change = Write("normal.csv", std::string(kHeader) +
                                                         "20.9,0.8,0.38,trap,20,1,0,1,0\n"
                                                         "20.9,0.8,0.38,trap,20,2,0,1,0.04\n");
  EXPECT_NE(Message(run_change).find("run changes within cycle 1"), std::string::npos);
}

}  // namespace
}  // namespace emaphm::io
