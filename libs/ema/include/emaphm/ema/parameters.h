#pragma once
// Parameters of the actuators and the test bed: typed structs of doubles, SI units, defaulted to
// the representative landing-gear EMA (see docs/model.md, "Default parameter set", for where each
// value comes from). BedParameterTable() gives every field its dotted name, unit, range and
// description; that table is the single source for scenarios, --set, `emaphm targets` and faults.

#include <span>
#include <string>

#include "emaphm/sim/fault.h"
#include "emaphm/sim/parameters.h"

namespace emaphm::ema {

struct PhaseParams {
  double turns_fraction = 1.0;  ///< [1] effective turns / nominal turns (winding short < 1)
};

/// Three-phase star-connected BLDC motor.
struct MotorParams {
  double resistance = 1.2;         ///< [ohm] per phase at reference_temperature
  double temperature_coefficient = 0.00393;  ///< [1/K] copper
  double reference_temperature = 293.15;     ///< [K]
  double inductance = 1.0e-3;      ///< [H] per phase (self minus mutual)
  double ke = 0.25;                ///< [V*s/rad] per-phase back-EMF peak / mechanical speed
  double pole_pairs = 4.0;         ///< [1] integer
  double inertia = 2.0e-4;         ///< [kg*m^2] rotor + gearbox input, referred to the motor
  double damping = 1.0e-5;         ///< [N*m*s/rad] rotor viscous damping (windage)
  double flux_fraction = 1.0;      ///< [1] magnet flux / nominal (demagnetization < 1)
  PhaseParams phase_a, phase_b, phase_c;
};

/// Averaged inverter, current, velocity loops, current protection and undervoltage lockout.
struct DriveParams {
  double bus_voltage = 270.0;      ///< [V] nominal DC bus: the supply's source voltage
  double current_limit = 7.0;      ///< [A] DC-equivalent current command saturation
  /// [A] per-phase clamp: a phase whose measured current reaches it gets the opposite rail
  double phase_current_limit = 8.0;
  double trip_current = 0.0;       ///< [A] over-current trip threshold (0 = no trip)
  double trip_reset_time = 0.1;    ///< [s] a trip latches the inverter off this long
  double undervoltage_trip = 200.0;     ///< [V] bus below this disables the inverter
  double undervoltage_release = 230.0;  ///< [V] bus above this re-enables it
  double current_kp = 6.0;         ///< [V/A] current PI proportional gain
  double current_ki = 7200.0;      ///< [V/(A*s)] current PI integral gain
  double emf_feedforward = 1.0;    ///< [1] weight of the back-EMF voltage feed-forward
  double speed_kp = 0.25;          ///< [A*s/rad] velocity PI proportional gain
  double speed_ki = 20.0;          ///< [A/rad] velocity PI integral gain
  double max_speed = 500.0;        ///< [rad/s] speed command saturation
};

/// The DC supply of one drive: an ideal source V_s (DriveParams::bus_voltage) behind an internal
/// resistance R_s and a blocking diode, feeding the bus capacitance C, a bleed resistor and an
/// optional brake chopper:
///   C dV/dt = a max(0, V_s - V) / R_s - i_inv - V / R_bleed - (chopper on) V / R_ch,
///   i_inv = sum_k v_k i_k / V  (lossless averaged inverter), a = connected.
/// Defaults: see docs/model.md, "DC supply".
struct SupplyParams {
  double resistance = 0.25;        ///< [ohm] R_s: source + feeder + input filter
  double capacitance = 1.0e-3;     ///< [F] C: DC-link capacitance
  double bleed_resistance = 1.0e4;  ///< [ohm] R_bleed: discharge resistor across C
  double connected = 1.0;          ///< [1] a: source availability (1 = on, 0 = lost)
  double chopper_threshold = 310.0;  ///< [V] chopper on above this (0 = no chopper)
  double chopper_hysteresis = 10.0;  ///< [V] chopper off below threshold - hysteresis
  double chopper_resistance = 30.0;  ///< [ohm] R_ch: brake resistor
};

/// Motor bearings: tau = (coulomb + friction * tau_capacity) * s(omega / smoothing_speed)
///                       + viscous * omega,  s(u) = u / sqrt(1 + u^2).
struct BearingParams {
  double coulomb = 0.02;           ///< [N*m]
  double viscous = 2.0e-5;         ///< [N*m*s/rad]
  double friction = 0.0;           ///< [1] extra friction / motor torque capacity (bearing wear)
  double smoothing_speed = 0.5;    ///< [rad/s]
};

struct GearboxParams {
  double ratio = 3.0;              ///< [1] motor speed / screw speed (1 = no gearbox)
  double efficiency = 0.95;        ///< [1] both directions
};

/// Ball screw with finite axial stiffness between screw and ram.
struct ScrewParams {
  double lead = 5.0e-3;            ///< [m/rev]
  double efficiency_forward = 0.90;   ///< [1] driving (rotation -> thrust)
  double efficiency_backward = 0.80;  ///< [1] back-driving (thrust -> rotation)
  double stiffness = 1.5e8;        ///< [N/m] axial stiffness screw + nut + bearings
  double damping = 2.0e3;          ///< [N*s/m] axial structural damping
  double backlash = 0.0;           ///< [m] total free play at the ram (dead zone)
  double jam_force = 0.0;          ///< [N] extra Coulomb force at the nut (ball-return jam)
  double mode_smoothing_power = 1.0;  ///< [W] smoothing of the driving/back-driving switch
};

struct RamParams {
  double mass = 8.0;               ///< [kg] ram + nut + rod end
  double stroke_min = 0.0;         ///< [m] retracted end stop
  double stroke_max = 0.10;        ///< [m] extended end stop
  double initial_position = 0.05;  ///< [m]
  double end_stop_stiffness = 1.0e8;  ///< [N/m]
  double end_stop_damping = 2.0e4;    ///< [N*s/m]
  double smoothing_velocity = 1.0e-3;  ///< [m/s] jam friction smoothing
};

/// Two-node thermal network (winding, motor surface) to ambient.
struct ThermalParams {
  double winding_capacitance = 200.0;   ///< [J/K]
  double surface_capacitance = 1800.0;  ///< [J/K]
  double winding_to_surface = 0.30;     ///< [K/W] thermal resistance
  double convection = 10.0;             ///< [W/(m^2*K)] film coefficient
  double area = 0.06;                   ///< [m^2] motor outer surface
  double emissivity = 0.8;              ///< [1] gray body
  double insulation_limit = 428.15;     ///< [K] class F (155 degC)
};

/// One sensor: y = quantize(x + noise * n, resolution).
struct SensorParams {
  double noise = 0.0;       ///< [unit] standard deviation
  double resolution = 0.0;  ///< [unit] quantization step (0 = none)
};

struct SensorSet {
  SensorParams ram_position{5.0e-6, 1.0e-6};
  SensorParams motor_angle{0.0, 3.8349519697141e-4};  ///< 16384 counts/rev encoder
  SensorParams phase_current{0.02, 0.005};           ///< all three phases
  SensorParams bus_voltage{0.2, 0.1};
  SensorParams bus_current{0.02, 0.005};
  SensorParams winding_temperature{0.1, 0.05};
  SensorParams surface_temperature{0.1, 0.05};
  /// [rad] electrical angle by which the Hall edges lead their nominal positions (a misplaced or
  /// wrongly switching Hall sensor: the "wrong edge" fault)
  double hall_offset = 0.0;
};

struct EmaParams {
  MotorParams motor;
  DriveParams drive;
  SupplyParams supply;
  BearingParams bearing;
  GearboxParams gearbox;
  ScrewParams screw;
  RamParams ram;
  ThermalParams thermal;
  SensorSet sensor;
};

struct LoadCellParams {
  double stiffness = 2.0e8;  ///< [N/m]
  double damping = 2.0e3;    ///< [N*s/m]
  SensorParams sensor{5.0, 1.0};
};

/// Master controller (test-bed level).
struct MasterParams {
  double position_kp = 40.0;      ///< [1/s] test EMA position loop
  double max_velocity = 0.12;     ///< [m/s] ram velocity command saturation
  double force_kp = 1.5e-4;       ///< [A/N] load EMA force loop proportional gain
  double force_ki = 0.03;         ///< [A/(N*s)] load EMA force loop integral gain
  double force_damping = 0.06;    ///< [A*s/rad] load motor speed error damping
  double force_feedforward = 1.0; ///< [1] weight of the force and inertia feed-forward
  /// [s] after the test drive regains authority its position reference rejoins the command
  /// from the measured position, critically damped with this time constant
  double rejoin_time = 0.25;
};

/// Motor-alone open-loop test.
struct MotorTestParams {
  double duty = 0.5;  ///< [1] six-step duty: line-line voltage = duty * bus voltage
};

struct BedParams {
  EmaParams test;
  EmaParams load;
  LoadCellParams load_cell;
  MasterParams master;
  MotorTestParams motor_test;
  double ambient_temperature = 293.15;  ///< [K]
};

/// The table of every BedParams field: "test.motor.resistance", "bed.load_cell.stiffness", ...
[[nodiscard]] const sim::ParameterTable<BedParams>& BedParameterTable();

/// The default landing-gear parameter set (the member initializers above).
[[nodiscard]] inline BedParams DefaultLandingGearParams() { return BedParams{}; }

/// A parameter value of one run, by its dotted name in BedParameterTable().
struct ParameterSetting {
  std::string name;
  double value = 0.0;
};

// Validity rules shared by the scenario loader (which adds file positions) and
// TestBed::ValidateRunSetup. Each returns "" when the rule holds, else the message.

/// `value` for parameter `index` of BedParameterTable(): inside the table's range (finite), and
/// an integer for pole pairs.
[[nodiscard]] std::string ParameterValueError(int index, double value);
/// Each EMA's stroke: stroke_max > stroke_min and stroke_min <= initial_position <= stroke_max.
[[nodiscard]] std::string StrokeError(const BedParams& p);
/// A parameter fault at full severity, p0 g (gain) or p0 + c (offset) on the nominal p0 in
/// `nominal`, stays inside the parameter's range. "" for a fault on a signal.
[[nodiscard]] std::string ParameterFaultError(const sim::Fault& fault, const BedParams& nominal);

/// Applies `settings` in order (each name must be in the table: aborts otherwise; validate with
/// ParameterValueError first).
void ApplyParameterSettings(std::span<const ParameterSetting> settings, BedParams* p);

}  // namespace emaphm::ema
