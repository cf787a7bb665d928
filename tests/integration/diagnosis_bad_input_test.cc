// Bad input to `emaphm diagnose`: a clear message naming the file and channel (or row), exit
// code 2, and no output file. NaN rows may instead be skipped with a warning when the config
// says input.skip_nan: true.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli_harness.h"
#include "emaphm/core/error.h"
#include "emaphm/diagnosis/reduced_model.h"
#include "emaphm/diagnosis/synthetic_plant.h"
#include "emaphm/io/csv.h"
#include "emaphm/io/hdf5.h"

namespace emaphm::diagnosis {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kConfig =
    std::string(EMAPHM_SOURCE_DIR) + "/examples/diagnosis/landing-gear.yaml";

using test::CliResult;

CliResult Cli(const std::vector<std::string>& args) { return test::RunCliCaptured(args); }

class DiagnoseBadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() / ("emaphm_diag_bad_" + std::to_string(::getpid()))).string();
    fs::create_directories(dir_);
    SyntheticPlantOptions o;
    o.duration = 3.0;
    ts_ = GenerateSyntheticRun(o);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Writes `ts` as CSV and runs `diagnose run` on it; returns the result and checks that no
  // output file was left behind on failure.
  CliResult Run(const TimeSeries& ts, const std::string& config = kConfig) {
    const std::string in = dir_ + "/in.csv", out = dir_ + "/out.h5";
    io::WriteTimeSeriesCsv(in, ts);
    CliResult r = Cli({"diagnose", "run", config, in, "-o", out});
    if (r.code != 0) {
      EXPECT_FALSE(fs::exists(out)) << "no partial output";
    }
    return r;
  }

  std::string dir_;
  TimeSeries ts_;
};

TEST_F(DiagnoseBadInput, MissingChannel) {
  TimeSeries ts;
  ts.time() = ts_.time();
  for (const auto& c : ts_.channels()) {
    if (c.name != "bed.sensor.load_cell") ts.Add(c.name, c.unit, c.description, c.values);
  }
  const CliResult r = Run(ts);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("in.csv"));
  EXPECT_THAT(r.err, HasSubstr("'bed.sensor.load_cell': missing channel"));
}

TEST_F(DiagnoseBadInput, WrongUnit) {
  TimeSeries ts = ts_;
  ts.Find("bed.sensor.load_cell")->unit = "A";
  const CliResult r = Run(ts);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("'bed.sensor.load_cell': channel has unit 'A'"));
}

TEST_F(DiagnoseBadInput, ConvertibleUnitIsAccepted) {
  // Same data in mm and kN: converted to SI on input, so the diagnosis runs.
  TimeSeries ts = ts_;
  for (double& v : ts.Find("test.sensor.ram_position")->values) v *= 1000.0;
  ts.Find("test.sensor.ram_position")->unit = "mm";
  const CliResult r = Run(ts);
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST_F(DiagnoseBadInput, NonMonotonicTime) {
  TimeSeries ts = ts_;
  std::swap(ts.time()[100], ts.time()[101]);
  const CliResult r = Run(ts);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("in.csv"));
  EXPECT_THAT(r.err, ::testing::ContainsRegex("time|increas"));
}

TEST_F(DiagnoseBadInput, NanSampleIsAnErrorUnlessSkippingIsConfigured) {
  TimeSeries ts = ts_;
  ts.Find("test.sensor.phase_b_current")->values[500] = NAN;
  const CliResult r = Run(ts);
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("in.csv"));
  EXPECT_THAT(r.err, ::testing::ContainsRegex("NaN|not a finite number|nan"));
  // With input.skip_nan: true the row is dropped with a warning and the run succeeds.
  std::ifstream f(kConfig);
  std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::string key = "skip_nan: false";
  text.replace(text.find(key), key.size(), "skip_nan: true");
  const std::string calib = "calibration: landing-gear.calibration.json";
  text.replace(text.find(calib), calib.size(),
               "calibration: " + std::string(EMAPHM_SOURCE_DIR) +
                   "/examples/diagnosis/landing-gear.calibration.json");
  const std::string cfg = dir_ + "/skip.yaml";
  std::ofstream(cfg) << text;
  const CliResult ok = Run(ts, cfg);
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_THAT(ok.err, HasSubstr("skipped 1 rows with NaN samples"));
}

TEST_F(DiagnoseBadInput, MismatchedLengths) {
  // Only possible in memory (both file formats tie every channel to the time vector): the
  // extraction names the channel.
  TimeSeries ts = ts_;
  ts.Find("test.sensor.bus_current")->values.pop_back();
  try {
    (void)ExtractSamples(ts, SignalNames{}, ExtractOptions{});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("'test.sensor.bus_current'"));
    EXPECT_THAT(std::string(e.what()), HasSubstr("samples but time has"));
  }
}

TEST_F(DiagnoseBadInput, UnknownConfigKeyNamesLineAndKey) {
  const std::string cfg = dir_ + "/bad.yaml";
  std::ofstream(cfg) << "window:\n  length: 1.0\n  stpe: 0.25\n";
  const CliResult r = Cli({"diagnose", "calibrate", cfg, kConfig, "-o", dir_ + "/c.json"});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("bad.yaml:3:"));
  EXPECT_THAT(r.err, HasSubstr("'window.stpe': unknown key (did you mean 'step'?)"));
  EXPECT_FALSE(fs::exists(dir_ + "/c.json"));
}

TEST_F(DiagnoseBadInput, MissingCalibrationIsAUsageError) {
  const std::string cfg = dir_ + "/nocal.yaml";
  std::ofstream(cfg) << "window: {length: 1.0}\n";
  const std::string in = dir_ + "/in.csv";
  io::WriteTimeSeriesCsv(in, ts_);
  const CliResult r = Cli({"diagnose", "run", cfg, in, "-o", dir_ + "/o.csv"});
  EXPECT_EQ(r.code, 2);
  EXPECT_THAT(r.err, HasSubstr("no calibration file"));
}

// A calibration whose fit stops at the iteration limit is a runtime failure (exit code 1) with
// the solver's status on stderr, and writes no calibration file; the same data with the default
// limit calibrate.
TEST_F(DiagnoseBadInput, CalibrationThatDoesNotConvergeWritesNothing) {
  SyntheticPlantOptions o;
  o.duration = 6.0;
  const std::string in = dir_ + "/healthy.csv", out = dir_ + "/cal.json";
  io::WriteTimeSeriesCsv(in, GenerateSyntheticRun(o));
  const std::string cfg = dir_ + "/one-iteration.yaml";
  std::ofstream(cfg) << "calibration_solver: {max_iterations: 1}\n";
  CliResult r = Cli({"diagnose", "calibrate", cfg, in, "-o", out});
  EXPECT_EQ(r.code, 1);
  EXPECT_THAT(r.err, HasSubstr("calibration did not converge (no_convergence after"));
  EXPECT_FALSE(fs::exists(out));
  const std::string ok = dir_ + "/default.yaml";
  std::ofstream(ok) << "calibration_solver: {max_iterations: 100}\n";
  r = Cli({"diagnose", "calibrate", ok, in, "-o", out});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out));
}

}  // namespace
}  // namespace emaphm::diagnosis
