// `--set key=value` overrides (ApplyOverride in scenario.cc): what they edit and the messages
// of bad ones. Every expected message below is what the CLI printed before the YAML reader
// moved from yaml-cpp to libyaml (checked with the earlier build).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "emaphm/ema/scenario.h"

namespace emaphm::ema {
namespace {

constexpr const char* kScenario =
    "duration: 1\n"
    "solver:\n"
    "  step: 1.0e-4\n"
    "parameters:\n"
    "  test.motor.resistance: 1.25\n"
    "sensors:\n"
    "  test.sensor.ram_position: {noise: 2.0e-6}\n"
    "faults:\n"
    "  - {target: test.motor.phase_a.turns_fraction, kind: gain, value: 0.9}\n";

Scenario Load(const std::vector<std::string>& sets) {
  return LoadScenarioString(kScenario, "s.yaml", sets);
}

double Param(const Scenario& s, const char* name) {
  const int i = BedParameterTable().Find(name);
  EXPECT_GE(i, 0) << name;
  return i >= 0 ? BedParameterTable().Get(s.params, i) : 0.0;
}

std::string ErrorOf(const std::vector<std::string>& sets) {
  try {
    (void)Load(sets);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioOverride, DottedKeysReplaceValuesAndCreateKeys) {
  const Scenario s = Load({"duration=2.5", "solver.step=5e-5", "test.motor.ke=0.05",
                           "parameters.test.motor.resistance=1.5",
                           "sensors.test.sensor.ram_position.noise=1e-6", "faults.0.value=0.8"});
  EXPECT_DOUBLE_EQ(s.sim.duration, 2.5);
  EXPECT_DOUBLE_EQ(s.sim.step, 5e-5);
  EXPECT_DOUBLE_EQ(Param(s, "test.motor.ke"), 0.05);  // a parameter name goes to parameters
  EXPECT_DOUBLE_EQ(Param(s, "test.motor.resistance"), 1.5);
  EXPECT_DOUBLE_EQ(Param(s, "test.sensor.ram_position.noise"), 1e-6);
  ASSERT_EQ(s.bed.faults.size(), 1u);
  ASSERT_EQ(s.overrides.size(), 6u);
  EXPECT_EQ(s.overrides[1], (std::pair<std::string, std::string>{"solver.step", "5e-5"}));
  // Later overrides win; a value is YAML, so a map replaces a scalar.
  EXPECT_DOUBLE_EQ(Load({"duration=~", "duration=3"}).sim.duration, 3.0);
  EXPECT_DOUBLE_EQ(Load({"solver={step: 2.5e-5}"}).sim.step, 2.5e-5);
}

TEST(ScenarioOverride, BadValuesAreReportedAtTheirOwnPositionOrTheKey) {
  // A value parsed from --set has its own text: line 1, column 1 of the scenario file's name.
  EXPECT_EQ(ErrorOf({"duration=abc"}), "s.yaml:1:1: 'duration': expected a number, got 'abc'");
  // An empty value has no position: the key's is used.
  EXPECT_EQ(ErrorOf({"duration="}), "s.yaml:1:1: 'duration': expected a number");
  EXPECT_EQ(ErrorOf({"solver.step="}), "s.yaml:3:3: 'solver.step': expected a number");
  // A created key has no position at all.
  EXPECT_EQ(ErrorOf({"solver.foo=1"}), "s.yaml: 'solver.foo': unknown key");
  EXPECT_EQ(ErrorOf({"parameters.x.y=2"}), "s.yaml:1:1: 'parameters.x.y': unknown parameter 'x.y'");
  EXPECT_EQ(ErrorOf({"sensors.x=2"}), "s.yaml: 'sensors..x': unknown key");
}

TEST(ScenarioOverride, BadPathsNameTheOverride) {
  EXPECT_EQ(ErrorOf({"duration.x=1"}), "--set: 'duration.x': 'duration' is not a map");
  EXPECT_EQ(ErrorOf({"faults.x=1"}),
            "--set: 'faults.x': 'x' is not a valid index into a list of 1");
  EXPECT_EQ(ErrorOf({"faults.1.value=1"}),
            "--set: 'faults.1.value': '1' is not a valid index into a list of 1");
  EXPECT_EQ(ErrorOf({"=3"}), "--set: '=3': expected key=value");
  EXPECT_EQ(ErrorOf({"duration"}), "--set: 'duration': expected key=value");
  EXPECT_EQ(ErrorOf({"duration=[1"}).rfind("--set: 'duration': bad value: ", 0), 0u);
  // Was a yaml-cpp exception (exit code 1); now bad input like the others.
  EXPECT_EQ(ErrorOf({"parameters=3", "test.motor.ke=1"}),
            "--set: 'test.motor.ke': 'parameters' is not a map");
}

}  // namespace
}  // namespace emaphm::ema
