#pragma once
// What a test bed is built from (its structure, BedConfig) and what one run of it sets
// (RunSetup). The split follows Drake's system/context: a TestBed is built once from a
// BedConfig and the nominal BedParams; each run makes a context from a RunSetup (seed, faults,
// parameter values), so one bed serves a whole campaign.
//
// Structure: configuration, fidelity, control mode, actuator options, sample rates and step,
// command and load profiles, motor-test options, and the fault slots (which targets and kinds
// the bed can fault: they fix its fault events and truth outputs). Run: the seed of every
// random stream, the fault in each slot (value, envelope), and parameter values that differ
// from the nominal ones (dispersion, sweeps).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "emaphm/core/enum_names.h"
#include "emaphm/core/waveforms.h"
#include "emaphm/ema/controllers.h"
#include "emaphm/sim/fault.h"
#include "emaphm/sim/profile.h"

namespace emaphm::ema {

enum class BedConfiguration { kTestBed, kSingleActuator, kMotorAlone };
constexpr auto EnumNames(BedConfiguration) {
  return std::array{EnumEntry{BedConfiguration::kTestBed, "test-bed"},
                    EnumEntry{BedConfiguration::kSingleActuator, "single-actuator"},
                    EnumEntry{BedConfiguration::kMotorAlone, "motor-alone"}};
}
enum class Fidelity { kFull, kReduced };
constexpr auto EnumNames(Fidelity) {
  return std::array{EnumEntry{Fidelity::kFull, "full"}, EnumEntry{Fidelity::kReduced, "reduced"}};
}
enum class MotorTestMode { kDuty, kPhaseVoltages };
constexpr auto EnumNames(MotorTestMode) {
  return std::array{EnumEntry{MotorTestMode::kDuty, "duty"},
                    EnumEntry{MotorTestMode::kPhaseVoltages, "phase-voltages"}};
}

/// Structural options of one actuator.
struct EmaConfig {
  bool gearbox = true;
  BackEmfShape back_emf = BackEmfShape::kTrapezoidal;
  /// motor angle sensor logged as <ema>.sensor.motor_angle; without it the drive commutates from
  /// Hall sensors and estimates speed from their edges (full fidelity; docs/model.md)
  bool encoder = true;
};

/// Sample rates [Hz] of the digital controllers and sensors.
struct Rates {
  double current_loop = 10000.0;
  double velocity_loop = 2000.0;
  double position_loop = 2000.0;  ///< master controller (position and force loops)
  double ram_position = 2000.0;
  double motor_angle = 10000.0;
  double phase_current = 10000.0;
  double bus = 2000.0;
  double temperature = 10.0;
  double load_cell = 2000.0;
};

struct BedConfig {
  BedConfiguration configuration = BedConfiguration::kTestBed;
  Fidelity fidelity = Fidelity::kFull;
  ControlMode test_mode = ControlMode::kPosition;
  EmaConfig test, load;
  Rates rates;
  double step = 1.0e-4;  ///< integration step [s]; sample periods are rounded to its multiples
  double log_period = 1.0e-3;  ///< [s] reduced fidelity samples log-only sensors at this period
  /// position [m] (position mode), ram velocity [m/s] (velocity mode), current [A] (torque mode)
  sim::Profile command = sim::Profile::Constant(0.05);
  /// load force [N] (compression positive), or load torque [N*m] for motor-alone
  sim::Profile load_profile = sim::Profile::Constant(0.0);
  MotorTestMode motor_test_mode = MotorTestMode::kDuty;
  bool locked_rotor = false;  ///< motor-alone: hold the rotor (stall test)
  sim::Profile phase_voltage[3] = {sim::Profile::Constant(0.0), sim::Profile::Constant(0.0),
                                   sim::Profile::Constant(0.0)};
  /// The faults a run may set: one slot per (target, kind), in order. Each slot has a truth
  /// output fault.<target>.<kind>; a run that leaves a slot empty keeps it inactive.
  std::vector<sim::FaultSlot> faults;
};

/// The variable part of one run. TestBed::ValidateRunSetup checks it against a bed.
struct RunSetup {
  uint64_t seed = 1;  ///< seeds every sensor-noise and fault-noise stream
  /// Faults of this run, each filling the first free slot of the bed with its target and kind
  /// (sim::ArrangeFaults).
  std::vector<sim::Fault> faults;
  /// Values replacing the bed's nominal parameters for this run, applied in order (the run's
  /// nominal values, on which parameter faults then act). Profiles are structure: a scenario
  /// without a position profile holds the bed's nominal test.ram.initial_position.
  std::vector<ParameterSetting> parameters;
};

/// A named signal that faults can target.
struct SignalInfo {
  std::string name;
  std::string unit;
  std::string description;
};

}  // namespace emaphm::ema
