#pragma once
// The virtual test bed as one sim::System.
//
// Configurations:
//   test-bed         test EMA (position control) against a load EMA (force control from the load
//                    cell), coupled through a load cell of finite stiffness and damping;
//   single-actuator  the test EMA against a prescribed external force (the load profile);
//   motor-alone      the test EMA's motor only, open loop: six-step at fixed duty from the bus, or
//                    prescribed phase voltages; load torque from the load profile.
//
// Continuous state (per EMA, 13 entries, names "<ema>.<name>"):
//   motor.phase_{a,b,c}_current [A], motor.angle [rad], motor.speed [rad/s], ram.position [m],
//   ram.velocity [m/s], motor.winding_temperature [K], motor.surface_temperature [K],
//   energy.electrical, energy.copper, energy.friction, energy.output [J] (running integrals of the
//   power terms, for the energy audit).
// Discrete state (held between samples): sensor samples, controller integrators, the applied
// phase voltages; it lives in BedContext as typed structs.
//
// Ports are internal: the master controller's outputs feed the drives, the drives' voltages feed
// the motors, the rams meet at the load cell. External inputs are the command profiles, the
// ambient temperature (parameter) and the faults.
//
// Events, applied in this order at a shared instant: parameter faults, sensor samplers, master
// controller (position/force loops), velocity loops, current loops (full fidelity only).
//
// Fidelity: full = per-phase R-L electrics and compliant drivetrain, integrated at the current
// loop period; reduced = quasi-static electrics (the current loop is ideal up to the bus voltage),
// rigid drivetrain, integrated at the velocity-loop period. See docs/model.md.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "emaphm/core/random.h"
#include "emaphm/ema/blocks.h"
#include "emaphm/ema/parameters.h"
#include "emaphm/sim/fault.h"
#include "emaphm/sim/profile.h"
#include "emaphm/sim/system.h"

namespace emaphm::ema {

enum class BedConfiguration { kTestBed, kSingleActuator, kMotorAlone };
enum class ControlMode { kPosition, kVelocity, kTorque };
enum class Fidelity { kFull, kReduced };
enum class MotorTestMode { kDuty, kPhaseVoltages };

[[nodiscard]] const char* ToString(BedConfiguration c);
[[nodiscard]] const char* ToString(ControlMode m);
[[nodiscard]] const char* ToString(Fidelity f);

/// Structural options of one actuator.
struct EmaConfig {
  bool gearbox = true;
  BackEmfShape back_emf = BackEmfShape::kTrapezoidal;
  bool encoder = true;  ///< motor angle sensor logged as <ema>.sensor.motor_angle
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
  std::vector<sim::Fault> faults;
  uint64_t seed = 1;
};

/// A named signal that faults can target.
struct SignalInfo {
  std::string name;
  std::string unit;
  std::string description;
};

/// Per-EMA signal slots.
enum EmaSignal : int {
  kSigRamPosition,
  kSigMotorAngle,
  kSigPhaseACurrent,
  kSigPhaseBCurrent,
  kSigPhaseCCurrent,
  kSigBusVoltage,
  kSigBusCurrent,
  kSigWindingTemperature,
  kSigSurfaceTemperature,
  kSigVoltageCommand,
  kSigCurrentCommand,
  kSigSpeedCommand,
  kNumEmaSignals
};
/// Bed-level slots follow the two EMAs' slots.
enum BedSignal : int {
  kSigCmdPosition = 2 * kNumEmaSignals,
  kSigCmdLoad,
  kSigLoadCell,
  kNumSignals
};

/// State indices within one EMA's 13-entry block.
enum EmaState : int {
  kIa, kIb, kIc, kTheta, kOmega, kX, kV, kTw, kTs, kEElec, kECopper, kEFriction, kEOutput,
  kEmaStates
};

/// Parameter-derived constants, recomputed whenever parameters change.
struct EmaDerived {
  Transmission tr;
  PhaseConstants phase;       ///< at the reference temperature (r scaled by temperature later)
  double kt = 0.0;            ///< nominal torque per DC-equivalent amp [N*m/A]
  double tau_capacity = 0.0;  ///< kt * current_limit [N*m]
  double pole_pairs = 4.0;
  // Precomputed for the derivative (no division in the hot path).
  BearingCoefficients bearing{};
  ThermalCoefficients thermal{};
  double inv_inertia = 0.0;             ///< 1 / J_rotor [1/(kg*m^2)]
  double inv_mass = 0.0;                ///< 1 / m_ram [1/kg]
  double ram_mass_r2 = 0.0;             ///< m_ram r^2, the ram reflected to the motor [kg*m^2]
  double inv_smoothing_velocity = 0.0;  ///< 1 / v_s [s/m] (jam and end-stop smoothing)
  double r_path = 0.0;   ///< reduced fidelity: sector-averaged path resistance at T_ref [ohm]
  double ke_path = 0.0;  ///< reduced fidelity: sector-averaged path back-EMF constant [V*s/rad]
};

/// Held (discrete) state of one EMA's drive and sensors.
struct EmaDiscrete {
  double v[3] = {0, 0, 0};       ///< applied terminal voltages [V]
  double xi_current[3] = {0, 0, 0};
  double i_cmd = 0.0;            ///< DC-equivalent current command after limit and faults [A]
  double xi_speed = 0.0;
  double omega_cmd = 0.0;        ///< [rad/s]
  double i_demand = 0.0;         ///< torque mode: current demand before the limit [A]
  double omega_meas = 0.0;       ///< [rad/s]
  double theta_prev = 0.0;       ///< motor angle sample at the previous velocity-loop instant
  bool speed_saturated = false;
  bool voltage_saturated = false;  ///< full fidelity: at the last current-loop sample
  int sector = -1;               ///< motor-alone six-step sector
  // sensor samples
  double ram_position = 0.0, motor_angle = 0.0, phase_current[3] = {0, 0, 0};
  double bus_voltage = 0.0, bus_current = 0.0, winding_temperature = 0.0,
         surface_temperature = 0.0;
};

struct MasterDiscrete {
  double position_cmd = 0.0;  ///< after faults [m]
  double load_cmd = 0.0;      ///< after faults [N]
  double load_cell = 0.0;     ///< load cell sample [N]
  double xi_force = 0.0;      ///< force-loop integrator [A]
};

class TestBed;

/// Everything that changes during a run.
class BedContext final : public sim::Context {
 public:
  BedParams params;   ///< effective (after parameter faults)
  BedParams nominal;  ///< as configured
  EmaDerived derived[2];
  double nominal_ke[2] = {0.0, 0.0};  ///< the drives' model of their motor's ke [V*s/rad]
  EmaDiscrete ema[2];
  MasterDiscrete master;
  sim::SignalFaults::State fault_state;
  std::vector<NormalBlockStream> sensor_noise;  ///< one named stream per sensor channel
  std::vector<SensorCoefficients> sensors;  ///< per stream, from the effective parameters
};

class TestBed final : public sim::System {
 public:
  /// Builds the bed. Fault targets must name signals or parameters (checked; the scenario
  /// loader validates user input with file positions before this).
  TestBed(BedConfig config, BedParams params);

  [[nodiscard]] const BedConfig& config() const { return config_; }
  [[nodiscard]] const BedParams& nominal_params() const { return params_; }

  /// Every signal faults can target, for this configuration.
  [[nodiscard]] static std::vector<SignalInfo> Signals(BedConfiguration configuration);
  /// Slot of a signal name, or -1.
  [[nodiscard]] static int FindSignal(const std::string& name);

  /// Recomputes derived constants (after editing context.params).
  void UpdateDerived(BedContext& context) const;
  /// Physical energy stored in one EMA: kinetic + magnetic + elastic [J].
  [[nodiscard]] double StoredEnergy(const BedContext& context, int ema) const;
  /// Load-cell compression force for the given state [N].
  [[nodiscard]] double LoadCellForce(const BedParams& p, const double* x) const;

  /// Number of EMAs with states (1 or 2).
  [[nodiscard]] int num_emas() const { return config_.configuration == BedConfiguration::kTestBed ? 2 : 1; }

 private:
  enum class EventType {
    kParameterFaults, kSampleAngle, kSampleCurrents, kSampleBus, kSampleRamPosition,
    kSampleTemperatures, kSampleLoadCell, kMaster, kVelocityLoop, kCurrentLoop, kCommutation
  };
  struct EventEntry {
    EventType type;
    int ema;
  };
  struct ParameterFault {
    int parameter;
    std::vector<int> faults;  // indices into config_.faults
  };

  [[nodiscard]] std::unique_ptr<sim::Context> DoCreateContext() const override;
  void DoCalcDerivatives(const sim::Context& context, double t, const double* x,
                         double* xdot) const override;
  void DoApplyEvent(int event_index, sim::Context& context) const override;
  void DoCalcOutputs(const sim::Context& context, double* y) const override;

  void AddEvent(const std::string& name, double rate, EventType type, int ema);
  void DeclareOutputs();
  /// Full fidelity: one EMA's derivatives with the force f_ext on its ram.
  void EmaDerivatives(int e, const BedContext& c, double t, const double* x, double f_ext,
                      double* xdot) const;
  /// Reduced fidelity: the same with the DC-equivalent electrics and the rigid drivetrain.
  void ReducedEmaDerivatives(int e, const BedContext& c, const double* x, double f_ext,
                             double* xdot) const;
  void MotorAloneDerivatives(const BedContext& c, double t, const double* x, double* xdot) const;
  /// Reduced fidelity: the DC-equivalent current I, the command clamped by the voltage the
  /// bus leaves over the path's back-EMF (sector-averaged path constants).
  double ReducedDcCurrent(int e, const BedContext& c, const double* x) const;
  /// Reduced fidelity: the phase currents I g_k(theta) (for sensors and outputs).
  void ReducedCurrents(int e, const BedContext& c, const double* x, double i[3]) const;
  double SampleSensor(BedContext& c, int stream, int slot, double truth) const;
  /// The sensor parameters behind a noise stream index.
  static const SensorParams& SensorOf(const BedParams& p, int stream);
  double Fault(BedContext& c, int slot, double t, double y) const {
    return signal_faults_.Any(slot) ? signal_faults_.Apply(slot, t, y, c.fault_state) : y;
  }
  void ApplyParameterFaults(BedContext& c) const;
  /// The per-EMA part of UpdateDerived (not the sensor coefficients).
  void UpdateEmaDerived(BedContext& c) const;
  void CurrentLoop(int e, BedContext& c) const;
  void VelocityLoop(int e, BedContext& c) const;
  void Master(BedContext& c) const;
  void Commutate(BedContext& c) const;

  BedConfig config_;
  BedParams params_;
  sim::SignalFaults signal_faults_;
  std::vector<ParameterFault> parameter_faults_;
  bool sensor_parameter_faulted_ = false;  // a parameter fault targets a sensor parameter
  std::vector<EventEntry> event_entries_;
  std::vector<int> fault_truth_;  // fault index per truth output, in output order
  int first_fault_output_ = 0;
  std::vector<std::string> sensor_stream_names_;
  double load_cell_zero_ = 0.0;
  double period_current_ = 1e-4, period_velocity_ = 5e-4, period_master_ = 5e-4;
};

}  // namespace emaphm::ema
