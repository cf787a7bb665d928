// The scenario loader's vocabulary: one name table per enum (printing and parsing agree, and a
// misspelling names the accepted values as the loader always has), and the preset table (each
// preset expands to its documented fault; docs/faults.md).
#include <gtest/gtest.h>

#include <string>

#include "emaphm/core/error.h"
#include "emaphm/ema/scenario.h"

namespace emaphm::ema {
namespace {

template <typename E>
void ExpectRoundTrip() {
  for (const auto& entry : EnumNames(E{})) {
    EXPECT_EQ(ParseEnumName<E>(EnumName(entry.value)), entry.value) << entry.name;
  }
}

TEST(ScenarioEnums, EveryNamePrintsAndParsesBack) {
  ExpectRoundTrip<BedConfiguration>();
  ExpectRoundTrip<Fidelity>();
  ExpectRoundTrip<ControlMode>();
  ExpectRoundTrip<MotorTestMode>();
  EXPECT_STREQ(EnumName(BedConfiguration::kSingleActuator), "single-actuator");
  EXPECT_STREQ(EnumName(MotorTestMode::kPhaseVoltages), "phase-voltages");
}

std::string ErrorOf(const std::string& yaml) {
  try {
    (void)LoadScenarioString(yaml, "s.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ScenarioEnums, MisspellingsNameTheAcceptedValues) {
  const std::pair<const char*, const char*> cases[] = {
      {"duration: 1\nconfiguration: testbed\n",
       "unknown configuration 'testbed' (expected test-bed, single-actuator or motor-alone)"},
      {"duration: 1\nfidelity: low\n", "unknown fidelity 'low' (expected full or reduced)"},
      {"duration: 1\nsolver: {method: rk5}\n",
       "unknown solver method 'rk5' (expected rk4, rk3 or cvode)"},
      {"duration: 1\nactuators: {test: {control_mode: force}}\n",
       "unknown control mode 'force' (expected position, velocity or torque)"},
      {"duration: 1\nactuators: {load: {back_emf: square}}\n",
       "unknown back-EMF shape 'square' (expected trapezoidal or sinusoidal)"},
      {"duration: 1\nconfiguration: motor-alone\nmotor_test: {mode: pwm}\n",
       "mode must be duty or phase-voltages"},
      {"duration: 1\nfaults: [{target: cmd.load, kind: skew, value: 1}]\n",
       "unknown fault kind 'skew' (expected gain, bias, noise, stuck, drift or offset)"},
  };
  for (const auto& [yaml, message] : cases) {
    EXPECT_NE(ErrorOf(yaml).find(message), std::string::npos) << ErrorOf(yaml);
  }
}

TEST(FaultPresetTable, EachPresetExpandsToItsDocumentedFault) {
  ASSERT_EQ(FaultPresets().size(), 10u);
  EXPECT_EQ(FaultPresets().front().name, "power-loss");
  EXPECT_EQ(FaultPresets().back().keys, "signal: test.sensor.ram_position");
  const Scenario s = LoadScenarioString(R"(
duration: 1
faults:
  - {preset: power-loss, ema: load}
  - {preset: drive-output-disabled}
  - {preset: winding-short, phase: c, severity: 0.3}
  - {preset: bearing-wear}
  - {preset: position-sensor, mode: drift, value: 2.0e-4}
  - {preset: jam, force: 5000}
  - {preset: backlash}
  - {preset: demagnetization, severity: 0.1}
  - {preset: hall-sensor, mode: wrong-edge, value: 0.3}
  - {preset: stuck-sensor, signal: test.sensor.bus_current, value: 2}
)",
                                        "presets.yaml");
  struct Expected {
    const char* target;
    sim::FaultKind kind;
    double value;
  };
  const Expected expected[] = {
      {"load.supply.connected", sim::FaultKind::kGain, 0.0},
      {"test.drive.voltage_command", sim::FaultKind::kGain, 0.0},
      {"test.motor.phase_c.turns_fraction", sim::FaultKind::kGain, 0.7},
      {"test.bearing.friction", sim::FaultKind::kOffset, 0.05},
      {"test.sensor.ram_position", sim::FaultKind::kDrift, 2.0e-4},
      {"test.screw.jam_force", sim::FaultKind::kOffset, 5000.0},
      {"test.screw.backlash", sim::FaultKind::kOffset, 5e-4},
      {"test.motor.flux_fraction", sim::FaultKind::kGain, 0.9},
      {"test.sensor.hall_offset", sim::FaultKind::kOffset, 0.3},
      {"test.sensor.bus_current", sim::FaultKind::kStuck, 2.0},
  };
  ASSERT_EQ(s.run.faults.size(), 10u);
  ASSERT_EQ(s.bed.faults.size(), 10u);  // one slot per fault
  for (std::size_t i = 0; i < 10; ++i) {
    const auto& f = s.run.faults[i];
    EXPECT_EQ(f.target, expected[i].target) << i;
    EXPECT_EQ(f.kind, expected[i].kind) << i;
    EXPECT_DOUBLE_EQ(f.value, expected[i].value) << i;
    EXPECT_EQ(f.preset, FaultPresets()[i].name) << i;
    EXPECT_EQ(s.bed.faults[i].target, f.target);
    EXPECT_EQ(s.bed.faults[i].kind, f.kind);
  }
  EXPECT_NE(ErrorOf("duration: 1\nfaults: [{preset: windingshort}]\n")
                .find("unknown fault preset 'windingshort' (did you mean 'winding-short'?)"),
            std::string::npos);
  EXPECT_NE(ErrorOf("duration: 1\nfaults: [{preset: jam, severity: 1}]\n").find("unknown key"),
            std::string::npos);
  EXPECT_NE(ErrorOf("duration: 1\nconfiguration: single-actuator\n"
                    "faults: [{preset: jam, ema: load}]\n")
                .find("this configuration has no load EMA"),
            std::string::npos);
}

}  // namespace
}  // namespace emaphm::ema
