// `emaphm simulate` / `emaphm targets` end to end: determinism, bad input (exit code 2,
// file:line:column and key in the message, no output file), non-finite stop.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "run_cli.h"
#include "emaphm/core/error.h"
#include "emaphm/ema/scenario.h"
#include "emaphm/io/hdf5.h"

namespace {

namespace fs = std::filesystem;

std::string Scenario(const std::string& name) {
  return std::string(EMAPHM_SOURCE_DIR) + "/examples/scenarios/" + name + ".yaml";
}

int Cli(const std::vector<std::string>& args) { return emaphm::cli::RunCliArgs(args); }

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path TempDir() {
  const fs::path dir = fs::temp_directory_path() /
                       ("emaphm_sim_cli_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                        "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
  fs::create_directories(dir);
  return dir;
}

TEST(SimCli, SameSeedGivesBitIdenticalFiles) {
  const fs::path dir = TempDir();
  for (const char* ext : {"h5", "csv"}) {
    const std::string a = (dir / (std::string("a.") + ext)).string();
    const std::string b = (dir / (std::string("b.") + ext)).string();
    ASSERT_EQ(Cli({"simulate", Scenario("stuck-sensor"), "-q", "--set", "duration=1", "-o", a}), 0);
    ASSERT_EQ(Cli({"simulate", Scenario("stuck-sensor"), "-q", "--set", "duration=1", "-o", b}), 0);
    const std::string ca = ReadAll(a), cb = ReadAll(b);
    ASSERT_GT(ca.size(), 1000u);
    EXPECT_EQ(ca, cb) << ext;
  }
  // A different seed changes the noisy sensor channels.
  const std::string c = (dir / "c.csv").string();
  ASSERT_EQ(Cli({"simulate", Scenario("stuck-sensor"), "-q", "--set", "duration=1", "--set",
                 "seed=99", "-o", c}),
            0);
  EXPECT_NE(ReadAll(c), ReadAll((dir / "a.csv").string()));
  fs::remove_all(dir);
}

TEST(SimCli, WritesContractChannelsWithUnitsAndMetadata) {
  const fs::path dir = TempDir();
  const std::string out = (dir / "run.h5").string();
  const std::string summary = (dir / "summary.json").string();
  ASSERT_EQ(Cli({"simulate", Scenario("winding-short"), "-q", "--set", "duration=6", "-o", out,
                 "--summary-json", summary}),
            0);
  const emaphm::TimeSeries ts = emaphm::io::ReadTimeSeriesHdf5(out);
  const std::vector<std::pair<std::string, std::string>> contract = {
      {"cmd.position", "m"}, {"cmd.load", "N"}, {"test.sensor.ram_position", "m"},
      {"test.sensor.motor_angle", "rad"}, {"test.sensor.phase_a_current", "A"},
      {"test.sensor.phase_b_current", "A"}, {"test.sensor.phase_c_current", "A"},
      {"test.sensor.bus_voltage", "V"}, {"test.sensor.bus_current", "A"},
      {"test.sensor.winding_temperature", "K"}, {"test.sensor.surface_temperature", "K"},
      {"bed.sensor.load_cell", "N"}, {"test.drive.current_command", "A"},
      {"test.drive.current_limited", "1"}, {"test.motor.speed", "rad/s"},
      {"test.ram.position", "m"}, {"test.motor.torque", "N*m"},
      {"load.sensor.ram_position", "m"}, {"load.motor.speed", "rad/s"},
      {"fault.test.motor.phase_a.turns_fraction.gain", "1"}};
  for (const auto& [name, unit] : contract) {
    const emaphm::Channel* c = ts.Find(name);
    ASSERT_NE(c, nullptr) << name;
    EXPECT_EQ(c->unit, unit) << name;
  }
  EXPECT_EQ(ts.size(), 6001u);
  EXPECT_EQ(ts.metadata().at("seed"), "4");
  EXPECT_NE(ts.metadata().at("parameters").find("\"test.motor.resistance\""), std::string::npos);
  EXPECT_NE(ts.metadata().at("faults").find("turns_fraction"), std::string::npos);
  EXPECT_NE(ReadAll(summary).find("\"peak_phase_current\""), std::string::npos);
  // Channel selection.
  const std::string sel = (dir / "sel.csv").string();
  ASSERT_EQ(Cli({"simulate", Scenario("landing-gear"), "-q", "--set", "duration=0.1", "-o", sel,
                 "--channels", "cmd.*,test.sensor.*"}),
            0);
  const std::string text = ReadAll(sel);
  EXPECT_NE(text.find("test.sensor.ram_position"), std::string::npos);
  EXPECT_EQ(text.find("load.motor.speed"), std::string::npos);
  fs::remove_all(dir);
}

struct BadCase {
  const char* name;
  const char* yaml;
  const char* expect;  // substring of the message
  int line;            // expected line in the message (0: not checked)
};

class SimBadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(SimBadInput, ExitCode2WithLocationAndNoOutput) {
  const BadCase& c = GetParam();
  const fs::path dir = TempDir();
  const std::string yaml = (dir / "bad.yaml").string();
  {
    std::ofstream f(yaml);
    f << c.yaml;
  }
  const std::string out = (dir / "out.h5").string();
  testing::internal::CaptureStderr();
  const int code = Cli({"simulate", yaml, "-o", out, "-q"});
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 2) << err;
  EXPECT_NE(err.find(c.expect), std::string::npos) << err;
  if (c.line > 0) {
    EXPECT_NE(err.find(yaml + ":" + std::to_string(c.line) + ":"), std::string::npos) << err;
  }
  EXPECT_FALSE(fs::exists(out));
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find("out.h5"), std::string::npos)
        << "left " << entry.path();
  }
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SimBadInput,
    ::testing::Values(
        BadCase{"UnknownKey", "duration: 1\nsolver: {metod: rk4}\n", "'solver.metod': unknown key", 2},
        BadCase{"WrongType", "duration: fast\n", "duration", 1},
        BadCase{"MissingField", "seed: 3\n", "missing required field", 0},
        BadCase{"NegativeResistance", "duration: 1\nparameters:\n  test.motor.resistance: -1\n",
                "test.motor.resistance", 3},
        BadCase{"EfficiencyAboveOne",
                "duration: 1\nparameters:\n  test.screw.efficiency_forward: 1.2\n",
                "outside its valid range", 3},
        BadCase{"EndStopOutsideStroke",
                "duration: 1\nparameters:\n  test.ram.stroke_max: 0.04\n  "
                "test.ram.initial_position: 0.05\n",
                "outside the stroke", 0},
        BadCase{"UnknownFaultTarget",
                "duration: 1\nfaults:\n  - target: test.motor.phase_d.turns_fraction\n    kind: "
                "gain\n    value: 0.5\n",
                "unknown fault target", 3},
        BadCase{"UnknownProfile",
                "duration: 1\nprofiles:\n  load: {type: triangle, value: 3}\n",
                "unknown profile type 'triangle'", 3},
        BadCase{"UnknownFaultProfile",
                "duration: 1\nfaults:\n  - preset: power-loss\n    profile: {shape: sawtooth}\n",
                "unknown fault profile 'sawtooth'", 4},
        BadCase{"PositionOutsideStroke",
                "duration: 1\nprofiles:\n  position: {type: sine, offset: 0.05, amplitude: 0.08, "
                "frequency: 1}\n",
                "outside the stroke", 3},
        BadCase{"UnknownParameter", "duration: 1\nparameters:\n  test.motor.resistence: 1\n",
                "did you mean 'test.motor.resistance'", 3}),
    [](const auto& p) { return std::string(p.param.name); });

TEST(SimCli, BadSetOverrideIsExitCode2) {
  const fs::path dir = TempDir();
  const std::string out = (dir / "o.h5").string();
  testing::internal::CaptureStderr();
  EXPECT_EQ(Cli({"simulate", Scenario("landing-gear"), "-o", out, "--set", "test.motor.ke=-3"}), 2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("test.motor.ke"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
  fs::remove_all(dir);
}

TEST(SimCli, DivergenceStopsWithTimeAndStateAndExitCode1) {
  const fs::path dir = TempDir();
  const std::string out = (dir / "o.h5").string();
  // A drivetrain stiffness whose mode (sqrt(k / m) ~ 1e6 rad/s) is far beyond the RK4 stability
  // limit at the 100 us step (|h lambda| < 2.8) makes the state grow without bound.
  testing::internal::CaptureStderr();
  const int code = Cli({"simulate", Scenario("landing-gear"), "-q", "-o", out, "--set",
                        "test.screw.stiffness=1e13", "--set", "duration=2"});
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 1);
  EXPECT_NE(err.find("state 'test."), std::string::npos) << err;
  EXPECT_NE(err.find("at t = "), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out));
  // The rows streamed before the stop went to a temporary file, which is gone too.
  EXPECT_TRUE(fs::is_empty(dir)) << "left behind: " << fs::directory_iterator(dir)->path();
  fs::remove_all(dir);
}

TEST(SimCli, UnwritableOutputIsExitCode2BeforeSimulating) {
  const fs::path dir = TempDir();
  const std::string out = (dir / "missing" / "o.h5").string();
  testing::internal::CaptureStderr();
  EXPECT_EQ(Cli({"simulate", Scenario("landing-gear"), "-q", "-o", out}), 2);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("-o " + out), std::string::npos) << err;
  EXPECT_NE(err.find("does not exist"), std::string::npos) << err;
  EXPECT_EQ(err.find("HDF5-DIAG"), std::string::npos) << "no HDF5 error stack: " << err;
  fs::remove_all(dir);
}

TEST(SimCli, TargetsListsSignalsParametersAndPresets) {
  testing::internal::CaptureStdout();
  EXPECT_EQ(Cli({"targets", Scenario("landing-gear")}), 0);
  const std::string out = testing::internal::GetCapturedStdout();
  for (const char* s : {"test.motor.phase_a.turns_fraction", "test.bearing.friction",
                        "test.sensor.ram_position", "test.drive.voltage_command",
                        "bed.sensor.load_cell", "winding-short", "[ohm]"}) {
    EXPECT_NE(out.find(s), std::string::npos) << s;
  }
}

}  // namespace
