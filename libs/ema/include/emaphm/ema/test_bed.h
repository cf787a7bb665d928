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
// Structure and run (bed_config.h): the bed is built once from a BedConfig and the nominal
// BedParams; CreateContext(RunSetup) makes the context of one run, with its seed, its faults
// and its parameter values. One bed serves any number of runs, and a run on a shared bed is bit
// for bit the run on a bed built for it.
//
// Continuous state (per EMA, 17 entries, names "<ema>.<name>"):
//   motor.phase_{a,b,c}_current [A], motor.angle [rad], motor.speed [rad/s], ram.position [m],
//   ram.velocity [m/s], motor.winding_temperature [K], motor.surface_temperature [K],
//   energy.electrical, energy.copper, energy.friction, energy.output [J] (running integrals of the
//   power terms, for the energy audit), supply.bus_voltage [V] (the DC-link node),
//   energy.source, energy.supply_loss, energy.chopper [J] (the supply's audit).
// Discrete state (held between samples): sensor samples, controller states (controllers.h), the
// applied phase voltages; it lives in BedContext as typed structs.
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
//
// Sources: construction and runs in test_bed.cc, derivatives in test_bed_derivatives.cc, events
// (samplers, controllers) in test_bed_events.cc, outputs in test_bed_outputs.cc.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "emaphm/core/random.h"
#include "emaphm/ema/bed_config.h"
#include "emaphm/ema/blocks.h"
#include "emaphm/ema/controllers.h"
#include "emaphm/ema/parameters.h"
#include "emaphm/sim/fault.h"
#include "emaphm/sim/system.h"

namespace emaphm::ema {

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
  kSigHallSector,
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
  kVbus, kESource, kESupplyLoss, kEChopper,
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
  double inv_r_source = 0.0;  ///< a / R_s, the source branch's conductance [1/ohm]
  double inv_r_bleed = 0.0;   ///< 1 / R_bleed [1/ohm]
  double inv_r_chopper = 0.0; ///< 1 / R_ch [1/ohm]
  double inv_capacitance = 0.0;  ///< 1 / C [1/F]
  /// Reduced fidelity: exp(-h G_t / C) over one step, [source conducting][chopper on]
  double link_decay[2][2] = {{1.0, 1.0}, {1.0, 1.0}};
  double r_path = 0.0;   ///< reduced fidelity: sector-averaged path resistance at T_ref [ohm]
  double ke_path = 0.0;  ///< reduced fidelity: sector-averaged path back-EMF constant [V*s/rad]
};

/// Held (discrete) state of one EMA's drive and sensors.
struct EmaDiscrete {
  double v[3] = {0, 0, 0};       ///< terminal voltages applied at the last sample [V]
  double m[3] = {0, 0, 0};       ///< the same as fractions of the bus then: v_k(t) = m_k V(t)
  CurrentLoopState current;
  DriveProtectionState protection;
  bool enabled = true;           ///< inverter enabled (no undervoltage lockout, no trip)
  bool authority = true;         ///< enabled and its output not disabled by a fault
  bool chopper_on = false;       ///< brake chopper conducting
  double energy_inductance = 0.0;  ///< work of the inductance changes, -sum int i^2/2 dL [J]
  double i_cmd = 0.0;            ///< DC-equivalent current command after limit and faults [A]
  VelocityLoopState velocity;
  double omega_cmd = 0.0;        ///< [rad/s]
  double i_demand = 0.0;         ///< torque mode: current demand before the limit [A]
  double omega_meas = 0.0;       ///< [rad/s]
  bool speed_saturated = false;
  bool voltage_saturated = false;  ///< full fidelity: at the last current-loop sample
  int sector = -1;               ///< motor-alone six-step sector
  int hall_sector = 0;           ///< Hall sensors' sector after faults (encoder: false)
  HallSpeedState hall;           ///< speed from the Hall edges (encoder: false)
  double hall_angle = 0.0;       ///< electrical angle at the last Hall sample [rad]
  // sensor samples
  double ram_position = 0.0, motor_angle = 0.0, phase_current[3] = {0, 0, 0};
  double bus_voltage = 0.0, bus_current = 0.0, winding_temperature = 0.0,
         surface_temperature = 0.0;
};

struct MasterDiscrete {
  double position_cmd = 0.0;  ///< after faults [m]
  RejoinState rejoin;         ///< the test EMA's position reference after an outage
  double load_cmd = 0.0;      ///< after faults [N]
  double load_cell = 0.0;     ///< load cell sample [N]
  ForceLoopState force;
};

/// Everything that changes during a run, and the run's setup. Created by TestBed::CreateContext.
class BedContext final : public sim::Context {
 public:
  BedParams params;  ///< effective: the run's parameters after parameter faults
  EmaDerived derived[2];
  double nominal_ke[2] = {0.0, 0.0};  ///< the drives' model of their motor's ke [V*s/rad]
  double load_cell_zero = 0.0;  ///< x_t0 + x_l0, the rams' initial positions [m]
  EmaDiscrete ema[2];
  MasterDiscrete master;
  uint64_t seed = 1;
  std::vector<sim::Fault> faults;  ///< the run's fault in each of the bed's slots
  /// The run's nominal value of each faulted parameter (before faults), per parameter fault.
  std::vector<double> parameter_nominal;
  sim::SignalFaults::State fault_state;
  std::vector<NormalBlockStream> sensor_noise;  ///< one named stream per sensor channel
  std::vector<SensorCoefficients> sensors;  ///< per stream, from the effective parameters
};

class TestBed final : public sim::System {
 public:
  /// Builds the bed. Fault slots must name signals or parameters with a kind valid on them
  /// (checked; the scenario loader validates user input with file positions before this).
  TestBed(BedConfig config, BedParams params);

  [[nodiscard]] const BedConfig& config() const { return config_; }
  [[nodiscard]] const BedParams& nominal_params() const { return params_; }

  /// Every signal faults can target, for this configuration.
  [[nodiscard]] static std::vector<SignalInfo> Signals(BedConfiguration configuration);
  /// Slot of a signal name, or -1.
  [[nodiscard]] static int FindSignal(const std::string& name);

  /// True if `setup` fits this bed: every fault has a free slot of its target and kind, every
  /// parameter setting names a parameter and is valid (ParameterValueError), the strokes still
  /// bound the initial positions, and every parameter fault stays in range at full severity.
  /// Otherwise false, with the reason in `error`.
  [[nodiscard]] bool ValidateRunSetup(const RunSetup& setup, std::string* error) const;
  /// The context of one run, at t = 0. Aborts on a setup ValidateRunSetup rejects.
  /// (sim::System::CreateDefaultContext() is the run of RunSetup{}: seed 1, no faults.)
  [[nodiscard]] std::unique_ptr<BedContext> CreateContext(const RunSetup& setup) const;
  /// The run's nominal parameters: the bed's, with the setup's settings applied.
  [[nodiscard]] BedParams RunParameters(const RunSetup& setup) const;

  /// Recomputes derived constants (after editing context.params).
  void UpdateDerived(BedContext& context) const;
  /// Physical energy stored in one EMA: kinetic + magnetic + elastic [J].
  [[nodiscard]] double StoredEnergy(const BedContext& context, int ema) const;
  /// Load-cell compression force for the state x [N].
  [[nodiscard]] double LoadCellForce(const BedContext& context, const double* x) const;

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
    std::vector<int> slots;  // fault slots acting on it, in slot order
  };

  // Construction (test_bed.cc).
  void RouteFaults();
  void DeclareStatesAndEvents();
  void AddEvent(const std::string& name, double rate, EventType type, int ema);
  void DeclareOutputs();  // test_bed_outputs.cc
  void DeclareFaultOutputs();
  [[nodiscard]] std::unique_ptr<sim::Context> DoCreateContext() const override;
  /// CreateContext after validation: the run's parameters, faults, streams and initial state.
  [[nodiscard]] std::unique_ptr<BedContext> DoCreateRunContext(const RunSetup& setup) const;
  void ApplyParameterFaults(BedContext& c) const;
  /// The per-EMA part of UpdateDerived (not the sensor coefficients).
  void UpdateEmaDerived(BedContext& c) const;

  // Derivatives (test_bed_derivatives.cc).
  void DoCalcDerivatives(const sim::Context& context, double t, const double* x,
                         double* xdot) const override;
  /// Full fidelity: one EMA's derivatives with the force f_ext on its ram.
  void EmaDerivatives(int e, const BedContext& c, double t, const double* x, double f_ext,
                      double* xdot) const;
  /// Reduced fidelity: the same with the DC-equivalent electrics and the rigid drivetrain.
  void ReducedEmaDerivatives(int e, const BedContext& c, const double* x, double f_ext,
                             double* xdot) const;
  void MotorAloneDerivatives(const BedContext& c, double t, const double* x, double* xdot) const;

  // Events (test_bed_events.cc).
  void DoApplyEvent(int event_index, sim::Context& context) const override;
  double SampleSensor(BedContext& c, int stream, int slot, double truth) const;
  double Fault(BedContext& c, int signal, double t, double y) const {
    return signal_faults_.Any(signal)
               ? signal_faults_.Apply(signal, t, y, c.faults, c.fault_state)
               : y;
  }
  void CurrentLoop(int e, BedContext& c) const;
  void VelocityLoop(int e, BedContext& c) const;
  void Master(BedContext& c) const;
  void Commutate(BedContext& c) const;
  /// Hall sensors of EMA e (encoder: false): the sector after faults and the edge speed.
  void SampleHalls(int e, BedContext& c) const;
  /// Drive protection and the brake chopper of EMA e at a control sample.
  void DriveStatus(int e, BedContext& c) const;
  /// Reduced fidelity: the DC link over one step (exponential in the source branch).
  void ReducedSupplyStep(int e, BedContext& c) const;
  /// Flux-conserving current jump where a parameter fault changed an inductance (d(L i)/dt).
  void ConserveFlux(BedContext& c, const PhaseConstants old[2]) const;

  // Outputs (test_bed_outputs.cc).
  void DoCalcOutputs(const sim::Context& context, double* y) const override;

  BedConfig config_;
  BedParams params_;
  sim::SignalFaults signal_faults_;
  std::vector<ParameterFault> parameter_faults_;
  bool sensor_parameter_faulted_ = false;  // a parameter fault targets a sensor parameter
  std::vector<EventEntry> event_entries_;
  std::vector<std::string> sensor_stream_names_;
  double period_current_ = 1e-4, period_velocity_ = 5e-4, period_master_ = 5e-4;
  double period_angle_ = 1e-4;
};

}  // namespace emaphm::ema
