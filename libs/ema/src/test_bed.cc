#include "emaphm/ema/test_bed.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "emaphm/core/error.h"

namespace emaphm::ema {

namespace {

const char* const kEmaPrefix[2] = {"test", "load"};

struct EmaSignalSpec {
  const char* suffix;
  const char* unit;
  const char* description;
};
const EmaSignalSpec kEmaSignalSpecs[kNumEmaSignals] = {
    {"sensor.ram_position", "m", "LVDT ram position"},
    {"sensor.motor_angle", "rad", "motor angle sensor (encoder/resolver)"},
    {"sensor.phase_a_current", "A", "phase A current sensor"},
    {"sensor.phase_b_current", "A", "phase B current sensor"},
    {"sensor.phase_c_current", "A", "phase C current sensor"},
    {"sensor.bus_voltage", "V", "DC bus voltage sensor"},
    {"sensor.bus_current", "A", "DC bus current sensor"},
    {"sensor.winding_temperature", "K", "winding thermocouple"},
    {"sensor.surface_temperature", "K", "motor surface thermocouple"},
    {"drive.voltage_command", "V", "inverter phase-voltage command (motor power; gain 0 = loss of power)"},
    {"drive.current_command", "A", "DC-equivalent current command after limiting"},
    {"drive.speed_command", "rad/s", "motor speed command to the velocity loop"},
};

// Sensor noise stream index per EMA: one per sensor channel.
enum SensorStream : int {
  kStreamRamPosition, kStreamMotorAngle, kStreamPhaseA, kStreamPhaseB, kStreamPhaseC,
  kStreamBusVoltage, kStreamBusCurrent, kStreamWinding, kStreamSurface, kStreamsPerEma
};
constexpr int kStreamLoadCell = 2 * kStreamsPerEma;

}  // namespace

const char* ToString(BedConfiguration c) {
  switch (c) {
    case BedConfiguration::kTestBed:
      return "test-bed";
    case BedConfiguration::kSingleActuator:
      return "single-actuator";
    case BedConfiguration::kMotorAlone:
      return "motor-alone";
  }
  return "?";
}
const char* ToString(ControlMode m) {
  switch (m) {
    case ControlMode::kPosition:
      return "position";
    case ControlMode::kVelocity:
      return "velocity";
    case ControlMode::kTorque:
      return "torque";
  }
  return "?";
}
const char* ToString(Fidelity f) { return f == Fidelity::kFull ? "full" : "reduced"; }

std::vector<SignalInfo> TestBed::Signals(BedConfiguration configuration) {
  std::vector<SignalInfo> out;
  const int n = configuration == BedConfiguration::kTestBed ? 2 : 1;
  for (int e = 0; e < n; ++e) {
    for (int s = 0; s < kNumEmaSignals; ++s) {
      if (configuration == BedConfiguration::kMotorAlone &&
          (s == kSigRamPosition || s == kSigCurrentCommand || s == kSigSpeedCommand)) {
        continue;
      }
      out.push_back({fmt::format("{}.{}", kEmaPrefix[e], kEmaSignalSpecs[s].suffix),
                     kEmaSignalSpecs[s].unit, kEmaSignalSpecs[s].description});
    }
  }
  if (configuration != BedConfiguration::kMotorAlone) {
    out.push_back({"cmd.position", "m", "position command to the test EMA"});
  }
  out.push_back({"cmd.load", configuration == BedConfiguration::kMotorAlone ? "N*m" : "N",
                 configuration == BedConfiguration::kMotorAlone ? "load torque on the motor"
                                                               : "load force command"});
  if (configuration == BedConfiguration::kTestBed) {
    out.push_back({"bed.sensor.load_cell", "N", "load cell (compression positive)"});
  }
  return out;
}

int TestBed::FindSignal(const std::string& name) {
  for (int e = 0; e < 2; ++e) {
    for (int s = 0; s < kNumEmaSignals; ++s) {
      if (name == fmt::format("{}.{}", kEmaPrefix[e], kEmaSignalSpecs[s].suffix)) {
        return e * kNumEmaSignals + s;
      }
    }
  }
  if (name == "cmd.position") return kSigCmdPosition;
  if (name == "cmd.load") return kSigCmdLoad;
  if (name == "bed.sensor.load_cell") return kSigLoadCell;
  return -1;
}

TestBed::TestBed(BedConfig config, BedParams params)
    : config_(std::move(config)), params_(params), signal_faults_(kNumSignals) {
  const auto& table = BedParameterTable();
  // Faults: route each to a signal slot or a parameter.
  for (std::size_t i = 0; i < config_.faults.size(); ++i) {
    const auto& f = config_.faults[i];
    const int slot = FindSignal(f.target);
    if (slot >= 0) {
      EMAPHM_CHECK(f.IsSignalKind(), fmt::format("fault kind not valid on signal '{}'", f.target));
      signal_faults_.Add(slot, f);
      continue;
    }
    const int param = table.Find(f.target);
    EMAPHM_CHECK(param >= 0, fmt::format("unknown fault target '{}'", f.target));
    EMAPHM_CHECK(f.IsParameterKind(),
                 fmt::format("fault kind not valid on parameter '{}'", f.target));
    auto it = std::find_if(parameter_faults_.begin(), parameter_faults_.end(),
                           [&](const ParameterFault& pf) { return pf.parameter == param; });
    if (it == parameter_faults_.end()) {
      parameter_faults_.push_back({param, {}});
      it = parameter_faults_.end() - 1;
    }
    it->faults.push_back(static_cast<int>(i));
  }

  // Continuous states.
  const char* names[kEmaStates] = {
      "motor.phase_a_current", "motor.phase_b_current", "motor.phase_c_current", "motor.angle",
      "motor.speed", "ram.position", "ram.velocity", "motor.winding_temperature",
      "motor.surface_temperature", "energy.electrical", "energy.copper", "energy.friction",
      "energy.output"};
  for (int e = 0; e < 2; ++e) {
    for (int k = 0; k < kEmaStates; ++k) {
      if (e == 1 && num_emas() == 1) break;
      DeclareContinuousState(fmt::format("{}.{}", kEmaPrefix[e], names[k]));
    }
  }

  // Events, in application order.
  const bool full = config_.fidelity == Fidelity::kFull;
  const auto& r = config_.rates;
  for (const auto& pf : parameter_faults_) {
    if (BedParameterTable().info(pf.parameter).name.find("sensor") != std::string::npos) {
      sensor_parameter_faulted_ = true;
    }
  }
  if (!parameter_faults_.empty()) {
    AddEvent("faults.parameters", full ? r.current_loop : r.velocity_loop,
             EventType::kParameterFaults, 0);
  }
  const bool motor_alone = config_.configuration == BedConfiguration::kMotorAlone;
  for (int e = 0; e < num_emas(); ++e) {
    const std::string p = kEmaPrefix[e];
    AddEvent(p + ".sensor.motor_angle", r.motor_angle, EventType::kSampleAngle, e);
    AddEvent(p + ".sensor.phase_current", r.phase_current, EventType::kSampleCurrents, e);
    AddEvent(p + ".sensor.bus", r.bus, EventType::kSampleBus, e);
    if (!motor_alone) AddEvent(p + ".sensor.ram_position", r.ram_position,
                               EventType::kSampleRamPosition, e);
    AddEvent(p + ".sensor.temperature", r.temperature, EventType::kSampleTemperatures, e);
  }
  if (config_.configuration == BedConfiguration::kTestBed) {
    AddEvent("bed.sensor.load_cell", r.load_cell, EventType::kSampleLoadCell, 0);
  }
  if (motor_alone) {
    AddEvent("motor_test.commutation", r.current_loop, EventType::kCommutation, 0);
  } else {
    AddEvent("bed.master", r.position_loop, EventType::kMaster, 0);
    for (int e = 0; e < num_emas(); ++e) {
      AddEvent(std::string(kEmaPrefix[e]) + ".drive.velocity_loop", r.velocity_loop,
               EventType::kVelocityLoop, e);
    }
    if (full) {
      for (int e = 0; e < num_emas(); ++e) {
        AddEvent(std::string(kEmaPrefix[e]) + ".drive.current_loop", r.current_loop,
                 EventType::kCurrentLoop, e);
      }
    }
  }
  for (int e = 0; e < 2; ++e) {
    for (int s = 0; s < kStreamsPerEma; ++s) {
      sensor_stream_names_.push_back(
          fmt::format("{}.{}", kEmaPrefix[e], kEmaSignalSpecs[s].suffix));
    }
  }
  sensor_stream_names_.push_back("bed.sensor.load_cell");
  load_cell_zero_ = params_.test.ram.initial_position + params_.load.ram.initial_position;
  DeclareOutputs();
}

void TestBed::AddEvent(const std::string& name, double rate, EventType type, int ema) {
  EMAPHM_CHECK(rate > 0.0, fmt::format("rate of '{}' must be positive", name));
  // A sampler faster than the integration step samples once per step. In reduced fidelity the
  // samplers no controller reads (phase currents, bus, temperatures, the load EMA's LVDT) run
  // at most at the logging rate: their only consumer is the log.
  double period = 1.0 / rate;
  if (config_.fidelity == Fidelity::kReduced &&
      (type == EventType::kSampleCurrents || type == EventType::kSampleBus ||
       type == EventType::kSampleTemperatures ||
       (type == EventType::kSampleRamPosition && ema == 1))) {
    period = std::max(period, config_.log_period);
  }
  const double step = config_.step;
  const double ticks = std::max(1.0, std::round(period / step));
  period = ticks * step;
  DeclarePeriodicEvent(name, period, 0.0);
  event_entries_.push_back({type, ema});
  if (type == EventType::kCurrentLoop) period_current_ = period;
  if (type == EventType::kVelocityLoop) period_velocity_ = period;
  if (type == EventType::kMaster) period_master_ = period;
}

// ---- Outputs ------------------------------------------------------------------------------

void TestBed::DeclareOutputs() {
  const bool motor_alone = config_.configuration == BedConfiguration::kMotorAlone;
  if (!motor_alone) {
    switch (config_.test_mode) {
      case ControlMode::kPosition:
        DeclareOutput("cmd.position", "m", "position command to the test EMA");
        break;
      case ControlMode::kVelocity:
        DeclareOutput("cmd.velocity", "m/s", "ram velocity command to the test EMA");
        break;
      case ControlMode::kTorque:
        DeclareOutput("cmd.current", "A", "current command to the test EMA");
        break;
    }
    DeclareOutput("cmd.load", "N", "load force command (compression positive)");
  } else {
    DeclareOutput("cmd.load", "N*m", "load torque on the motor");
  }
  if (config_.configuration == BedConfiguration::kTestBed) {
    DeclareOutput("bed.sensor.load_cell", "N", "load cell reading (compression positive)");
  }
  DeclareOutput("bed.load_cell.force", motor_alone ? "N*m" : "N",
                motor_alone ? "load torque (truth)" : "force on the test ram (truth, compression positive)");
  for (int e = 0; e < num_emas(); ++e) {
    const std::string p = kEmaPrefix[e];
    for (int s = 0; s <= kSigSurfaceTemperature; ++s) {
      if (s == kSigRamPosition && motor_alone) continue;
      if (s == kSigMotorAngle && !(e == 0 ? config_.test : config_.load).encoder) continue;
      DeclareOutput(p + "." + kEmaSignalSpecs[s].suffix, kEmaSignalSpecs[s].unit,
                    kEmaSignalSpecs[s].description);
    }
    if (!motor_alone) {
      DeclareOutput(p + ".drive.current_command", "A",
                    "DC-equivalent current demand after limiting");
      DeclareOutput(p + ".drive.current_limited", "1",
                    "1 while the current limit or the bus voltage saturates");
      DeclareOutput(p + ".drive.speed_command", "rad/s", "motor speed command");
    }
    DeclareOutput(p + ".motor.speed", "rad/s", "motor speed (truth)");
    DeclareOutput(p + ".motor.angle", "rad", "motor angle (truth)");
    DeclareOutput(p + ".motor.torque", "N*m", "electromagnetic torque (truth)");
    DeclareOutput(p + ".motor.phase_a_current", "A", "phase A current (truth)");
    DeclareOutput(p + ".motor.phase_b_current", "A", "phase B current (truth)");
    DeclareOutput(p + ".motor.phase_c_current", "A", "phase C current (truth)");
    DeclareOutput(p + ".motor.winding_temperature", "K", "winding temperature (truth)");
    DeclareOutput(p + ".motor.surface_temperature", "K", "surface temperature (truth)");
    if (!motor_alone) {
      DeclareOutput(p + ".ram.position", "m", "ram position (truth)");
      DeclareOutput(p + ".ram.velocity", "m/s", "ram velocity (truth)");
    }
    DeclareOutput(p + ".energy.electrical", "J", "electrical energy into the motor terminals");
    DeclareOutput(p + ".energy.copper", "J", "copper losses");
    DeclareOutput(p + ".energy.friction", "J",
                  "friction and transmission losses (bearing, screw, gearbox, damping, stops)");
    DeclareOutput(p + ".energy.output", "J", "work done by the ram on its load");
    DeclareOutput(p + ".energy.stored", "J", "kinetic + magnetic + elastic energy");
  }
  first_fault_output_ = static_cast<int>(outputs().size());
  std::vector<std::string> used;
  for (std::size_t i = 0; i < config_.faults.size(); ++i) {
    const auto& f = config_.faults[i];
    std::string name = fmt::format("fault.{}.{}", f.target, sim::FaultKindName(f.kind));
    if (std::find(used.begin(), used.end(), name) != used.end()) name += fmt::format(".{}", i);
    used.push_back(name);
    std::string unit = "1";
    if (f.kind != sim::FaultKind::kGain && f.kind != sim::FaultKind::kStuck) {
      const int slot = FindSignal(f.target);
      if (slot >= 0) {
        for (const auto& s : Signals(BedConfiguration::kTestBed)) {
          if (s.name == f.target) unit = s.unit;
        }
      } else {
        unit = BedParameterTable().info(BedParameterTable().Find(f.target)).unit;
      }
    }
    DeclareOutput(name, unit, fmt::format("fault truth: {} {} ({})", f.target,
                                          sim::FaultKindName(f.kind), f.envelope.Describe()));
    fault_truth_.push_back(static_cast<int>(i));
  }
}

std::unique_ptr<sim::Context> TestBed::DoCreateContext() const {
  auto c = std::make_unique<BedContext>();
  c->params = params_;
  c->nominal = params_;
  c->continuous_state().assign(static_cast<std::size_t>(num_continuous_states()), 0.0);
  auto& x = c->continuous_state();
  for (int e = 0; e < num_emas(); ++e) {
    const EmaParams& p = e == 0 ? params_.test : params_.load;
    double* xe = x.data() + e * kEmaStates;
    xe[kX] = p.ram.initial_position;
    xe[kTw] = params_.ambient_temperature;
    xe[kTs] = params_.ambient_temperature;
    c->ema[e].ram_position = p.ram.initial_position;
    c->ema[e].winding_temperature = params_.ambient_temperature;
    c->ema[e].surface_temperature = params_.ambient_temperature;
    c->ema[e].bus_voltage = p.drive.bus_voltage;
  }
  for (const auto& n : sensor_stream_names_) c->sensor_noise.emplace_back(config_.seed, n);
  c->fault_state = signal_faults_.MakeState(config_.seed);
  c->nominal_ke[0] = params_.test.motor.ke;
  c->nominal_ke[1] = params_.load.motor.ke;
  c->master.position_cmd = config_.command.Value(0.0);
  c->master.load_cmd = config_.load_profile.Value(0.0);
  UpdateDerived(*c);
  ApplyParameterFaults(*c);
  return c;
}

void TestBed::UpdateDerived(BedContext& c) const {
  UpdateEmaDerived(c);
  c.sensors.resize(static_cast<std::size_t>(kStreamLoadCell + 1));
  for (int st = 0; st <= kStreamLoadCell; ++st) {
    c.sensors[static_cast<std::size_t>(st)] = MakeSensorCoefficients(SensorOf(c.params, st));
  }
}

void TestBed::UpdateEmaDerived(BedContext& c) const {
  for (int e = 0; e < 2; ++e) {
    const EmaParams& p = e == 0 ? c.params.test : c.params.load;
    const EmaConfig& cfg = e == 0 ? config_.test : config_.load;
    EmaDerived& d = c.derived[e];
    d.tr = MakeTransmission(p.gearbox, p.screw, cfg.gearbox);
    d.kt = TorqueConstant(cfg.back_emf, p.motor.ke);
    d.tau_capacity = d.kt * p.drive.current_limit;
    d.pole_pairs = p.motor.pole_pairs;
    ComputePhaseConstants(p.motor, p.motor.reference_temperature, &d.phase);
    // Reduced fidelity's DC-equivalent path: sector averages of sum_k R_k g_k^2 and
    // sum_k ke_k g_k^2 (six-step: each phase conducts 2/3 of the time; sine: mean of g^2 = 1/2).
    const double share = cfg.back_emf == BackEmfShape::kSinusoidal ? 0.5 : 2.0 / 3.0;
    d.r_path = share * (d.phase.r[0] + d.phase.r[1] + d.phase.r[2]);
    d.ke_path = share * (d.phase.ke[0] + d.phase.ke[1] + d.phase.ke[2]);
    d.bearing = MakeBearingCoefficients(p.bearing, d.tau_capacity);
    d.thermal = MakeThermalCoefficients(p.thermal);
    d.inv_inertia = 1.0 / p.motor.inertia;
    d.inv_mass = 1.0 / p.ram.mass;
    d.ram_mass_r2 = p.ram.mass * d.tr.r * d.tr.r;
    d.inv_smoothing_velocity = 1.0 / p.ram.smoothing_velocity;
  }
}

void TestBed::ApplyParameterFaults(BedContext& c) const {
  if (parameter_faults_.empty()) return;
  const auto& table = BedParameterTable();
  const double t = c.time();
  for (const auto& pf : parameter_faults_) {
    double v = table.Get(c.nominal, pf.parameter);
    double add = 0.0;
    for (int fi : pf.faults) {
      const auto& f = config_.faults[static_cast<std::size_t>(fi)];
      const double a = f.envelope.At(t);
      if (f.kind == sim::FaultKind::kGain) {
        v *= 1.0 + a * (f.value - 1.0);
      } else {
        add += a * f.value;
      }
    }
    table.Set(c.params, pf.parameter, v + add);
  }
  // Runs at the current-loop rate: recompute the sensor coefficients only if a sensor
  // parameter is faulted.
  if (sensor_parameter_faulted_) {
    UpdateDerived(c);
  } else {
    UpdateEmaDerived(c);
  }
}

double TestBed::LoadCellForce(const BedParams& p, const double* x) const {
  const double* xt = x;
  const double* xl = x + kEmaStates;
  return p.load_cell.stiffness * (xt[kX] + xl[kX] - load_cell_zero_) +
         p.load_cell.damping * (xt[kV] + xl[kV]);
}

// ---- Continuous dynamics ------------------------------------------------------------------

namespace {
// Reduced fidelity's DC-equivalent current: the command, clamped to what the voltage the bus
// leaves over the path's back-EMF can drive, |R_path I + ke_path omega| <= V (six-step
// line-line; sinusoidal: path quantities are 1.5x phase ones and the phase-peak limit is
// V / sqrt(3)). The path constants are averaged over the commutation sectors (equal to the
// instantaneous ones for a symmetric motor; for an asymmetric one the 2 ms step could not
// resolve the sector ripple anyway). `voltage_gain` is the drive's voltage authority (1 =
// powered; faults on the voltage command scale it); with none, the windings are shorted
// through the inverter and carry the back-EMF current.
inline double DcCurrent(const EmaDerived& d, const EmaParams& p, bool sinusoidal,
                        double voltage_gain, double i_cmd, double thermal, double omega) {
  const double r_path = d.r_path * thermal;
  if (!(r_path > 0.0)) return i_cmd;
  const double kSineLimit = 1.5 / std::sqrt(3.0);  // folded at compile time
  const double v_avail =
      std::fabs(p.drive.bus_voltage * voltage_gain) * (sinusoidal ? kSineLimit : 1.0);
  const double emf = d.ke_path * omega;
  // The voltage the command needs; divide only when it exceeds what is available.
  const double needed = r_path * i_cmd + emf;
  if (v_avail == 0.0) return -emf / r_path;
  if (needed > v_avail) return (v_avail - emf) / r_path;
  if (needed < -v_avail) return (-v_avail - emf) / r_path;
  return i_cmd;
}
}  // namespace

double TestBed::ReducedDcCurrent(int e, const BedContext& c, const double* x) const {
  const EmaParams& p = e == 0 ? c.params.test : c.params.load;
  const EmaConfig& cfg = e == 0 ? config_.test : config_.load;
  const double* xe = x + e * kEmaStates;
  const double thermal =
      1.0 + p.motor.temperature_coefficient * (xe[kTw] - p.motor.reference_temperature);
  return DcCurrent(c.derived[e], p, cfg.back_emf == BackEmfShape::kSinusoidal, c.ema[e].v[0],
                   c.ema[e].i_cmd, thermal, xe[kOmega]);
}

void TestBed::ReducedCurrents(int e, const BedContext& c, const double* x, double i[3]) const {
  const EmaConfig& cfg = e == 0 ? config_.test : config_.load;
  const double dc = ReducedDcCurrent(e, c, x);
  double g[3];
  CommutationValues(cfg.back_emf, c.derived[e].pole_pairs * x[e * kEmaStates + kTheta], g);
  for (int k = 0; k < 3; ++k) i[k] = dc * g[k];
}

inline void TestBed::EmaDerivatives(int e, const BedContext& c, double /*t*/, const double* x,
                                    double f_ext, double* xdot) const {
  // Full fidelity: per-phase R-L electrics and the compliant drivetrain.
  const EmaParams& p = e == 0 ? c.params.test : c.params.load;
  const EmaConfig& cfg = e == 0 ? config_.test : config_.load;
  const EmaDerived& d = c.derived[e];
  const EmaDiscrete& dd = c.ema[e];
  const double* xe = x + e * kEmaStates;
  double* xd = xdot + e * kEmaStates;
  const double omega = xe[kOmega];
  const double v = xe[kV];
  const double thermal =
      1.0 + p.motor.temperature_coefficient * (xe[kTw] - p.motor.reference_temperature);
  double f[3];
  BackEmfShapes(cfg.back_emf, d.pole_pairs * xe[kTheta], f);
  MotorElectricalOutput me;
  MotorElectrical(d.phase, thermal, dd.v, xe + kIa, omega, f, &me);
  xd[kIa] = me.di[0];
  xd[kIb] = me.di[1];
  xd[kIc] = me.di[2];
  const double tau_bearing = BearingTorque(d.bearing, omega);
  const double tau_rotor = p.motor.damping * omega;
  const double f_stop = EndStopForce(p.ram, xe[kX], v);
  const double f_jam =
      p.screw.jam_force != 0.0 ? p.screw.jam_force * SmoothSign(v * d.inv_smoothing_velocity) : 0.0;
  const double pen = xe[kX] > p.ram.stroke_max ? xe[kX] - p.ram.stroke_max
                     : xe[kX] < p.ram.stroke_min ? xe[kX] - p.ram.stroke_min
                                                 : 0.0;
  const double p_stop_loss = (f_stop - p.ram.end_stop_stiffness * pen) * v;
  const double r = d.tr.r;
  const double delta = r * xe[kTheta] - (xe[kX] - p.ram.initial_position);
  const double delta_rate = r * omega - v;
  const double f_screw = DrivetrainForce(p.screw, delta, delta_rate);
  const double tau_trans = TransmissionMotorTorque(d.tr, f_screw, omega);
  const double half = 0.5 * p.screw.backlash;
  const double de = delta > half ? delta - half : (delta < -half ? delta + half : 0.0);
  const double p_trans_loss =
      (tau_trans - r * f_screw) * omega + (f_screw - p.screw.stiffness * de) * delta_rate;
  xd[kOmega] = (me.torque - tau_bearing - tau_rotor - tau_trans) * d.inv_inertia;
  xd[kV] = (f_screw - f_ext - f_stop - f_jam) * d.inv_mass;
  xd[kX] = v;
  xd[kTheta] = omega;
  ThermalDerivatives(d.thermal, me.p_copper, xe[kTw], xe[kTs], c.params.ambient_temperature,
                     xd + kTw, xd + kTs);
  xd[kEElec] = me.p_input;
  xd[kECopper] = me.p_copper;
  xd[kEFriction] = (tau_bearing + tau_rotor) * omega + p_trans_loss + f_jam * v + p_stop_loss;
  xd[kEOutput] = f_ext * v;
}

[[gnu::always_inline]] inline void TestBed::ReducedEmaDerivatives(int e, const BedContext& c, const double* x,
                                           double f_ext, double* xdot) const {
  // Reduced fidelity: the DC equivalent of the electrics (torque = ke_path I, copper loss =
  // R_path I^2, sector averages) and a rigid drivetrain, x = x0 + r theta, v = r omega. The nut
  // force is the quasi-static load F_q (ram force, end stop, jam) plus the ram's inertia:
  //   J w' = tau - tau_f - r k (F_q + m r w'),  k the transmission's efficiency factor.
  const EmaParams& p = e == 0 ? c.params.test : c.params.load;
  const EmaConfig& cfg = e == 0 ? config_.test : config_.load;
  const EmaDerived& d = c.derived[e];
  const EmaDiscrete& dd = c.ema[e];
  const double* xe = x + e * kEmaStates;
  double* xd = xdot + e * kEmaStates;
  const double omega = xe[kOmega];
  const double v = xe[kV];
  const double pos = xe[kX];
  const double thermal =
      1.0 + p.motor.temperature_coefficient * (xe[kTw] - p.motor.reference_temperature);
  const double dc = DcCurrent(d, p, cfg.back_emf == BackEmfShape::kSinusoidal, dd.v[0], dd.i_cmd,
                              thermal, omega);
  const double torque = d.ke_path * dc;
  const double p_copper = d.r_path * thermal * dc * dc;
  const double tau_loss = BearingTorque(d.bearing, omega) + p.motor.damping * omega;
  double f_q = f_ext, p_extra_loss = 0.0;
  if (pos > p.ram.stroke_max || pos < p.ram.stroke_min) [[unlikely]] {
    const double f_stop = EndStopForce(p.ram, pos, v);
    const double pen = pos > p.ram.stroke_max ? pos - p.ram.stroke_max : pos - p.ram.stroke_min;
    f_q += f_stop;
    p_extra_loss += (f_stop - p.ram.end_stop_stiffness * pen) * v;
  }
  if (p.screw.jam_force != 0.0) {
    const double f_jam = p.screw.jam_force * SmoothSign(v * d.inv_smoothing_velocity);
    f_q += f_jam;
    p_extra_loss += f_jam * v;
  }
  const double r = d.tr.r;
  const double kk = TransmissionFactor(d.tr, f_q, omega);
  const double acc =
      (torque - tau_loss - r * kk * f_q) / (p.motor.inertia + kk * d.ram_mass_r2);
  const double f_total = f_q + p.ram.mass * r * acc;
  xd[kIa] = xd[kIb] = xd[kIc] = 0.0;
  xd[kTheta] = omega;
  xd[kOmega] = acc;
  xd[kX] = r * omega;
  xd[kV] = r * acc;
  ThermalDerivatives(d.thermal, p_copper, xe[kTw], xe[kTs], c.params.ambient_temperature,
                     xd + kTw, xd + kTs);
  xd[kEElec] = p_copper + torque * omega;
  xd[kECopper] = p_copper;
  xd[kEFriction] = tau_loss * omega + (kk - 1.0) * r * f_total * omega + p_extra_loss;
  xd[kEOutput] = f_ext * v;
}

void TestBed::MotorAloneDerivatives(const BedContext& c, double t, const double* x,
                                    double* xd) const {
  const EmaParams& p = c.params.test;
  const EmaConfig& cfg = config_.test;
  const EmaDerived& d = c.derived[0];
  const EmaDiscrete& dd = c.ema[0];
  const double omega = x[kOmega];
  const double thermal =
      1.0 + p.motor.temperature_coefficient * (x[kTw] - p.motor.reference_temperature);
  PhaseConstants pc = d.phase;
  for (int k = 0; k < 3; ++k) pc.r[k] *= thermal;
  double f[3];
  BackEmfShapes(cfg.back_emf, d.pole_pairs * x[kTheta], f);
  double torque = 0.0, p_copper = 0.0, p_input = 0.0;
  if (config_.motor_test_mode == MotorTestMode::kDuty && dd.sector >= 0) {
    // Six-step: phase j at +V/2, phase k at -V/2, the third open (its current held at zero).
    static constexpr int kPos[6] = {0, 0, 1, 1, 2, 2};
    static constexpr int kNeg[6] = {1, 2, 2, 0, 0, 1};
    const int j = kPos[dd.sector], k = kNeg[dd.sector];
    const int o = 3 - j - k;
    const double vline = dd.v[j] - dd.v[k];
    const double ej = pc.ke[j] * omega * f[j], ek = pc.ke[k] * omega * f[k];
    const double i = x[kIa + j];
    const double di = (vline - (pc.r[j] + pc.r[k]) * i - (ej - ek)) / (pc.l[j] + pc.l[k]);
    xd[kIa + j] = di;
    xd[kIa + k] = -di;
    xd[kIa + o] = 0.0;
    torque = (pc.ke[j] * f[j] - pc.ke[k] * f[k]) * i;
    p_copper = (pc.r[j] + pc.r[k]) * i * i;
    p_input = vline * i;
  } else {
    MotorElectricalOutput me;
    MotorElectrical(pc, dd.v, x + kIa, omega, f, &me);
    for (int k = 0; k < 3; ++k) xd[kIa + k] = me.di[k];
    torque = me.torque;
    p_copper = me.p_copper;
    p_input = me.p_input;
  }
  const double tau_load = c.master.load_cmd;
  (void)t;
  const double tau_bearing = BearingTorque(p.bearing, d.tau_capacity, omega);
  const double tau_rotor = p.motor.damping * omega;
  xd[kTheta] = omega;
  xd[kOmega] = config_.locked_rotor
                   ? 0.0
                   : (torque - tau_bearing - tau_rotor - tau_load) / p.motor.inertia;
  xd[kX] = xd[kV] = 0.0;
  ThermalDerivatives(p.thermal, p_copper, x[kTw], x[kTs], c.params.ambient_temperature, xd + kTw,
                     xd + kTs);
  xd[kEElec] = p_input;
  xd[kECopper] = p_copper;
  xd[kEFriction] = (tau_bearing + tau_rotor) * omega;
  xd[kEOutput] = config_.locked_rotor ? 0.0 : tau_load * omega;
}

void TestBed::DoCalcDerivatives(const sim::Context& context, double t, const double* x,
                                double* xdot) const {
  const auto& c = static_cast<const BedContext&>(context);
  const bool reduced = config_.fidelity == Fidelity::kReduced;
  switch (config_.configuration) {
    case BedConfiguration::kTestBed: {
      const double f_lc = LoadCellForce(c.params, x);
      if (reduced) {
        ReducedEmaDerivatives(0, c, x, f_lc, xdot);
        ReducedEmaDerivatives(1, c, x, f_lc, xdot);
      } else {
        EmaDerivatives(0, c, t, x, f_lc, xdot);
        EmaDerivatives(1, c, t, x, f_lc, xdot);
      }
      break;
    }
    case BedConfiguration::kSingleActuator:
      if (reduced) {
        ReducedEmaDerivatives(0, c, x, c.master.load_cmd, xdot);
      } else {
        EmaDerivatives(0, c, t, x, c.master.load_cmd, xdot);
      }
      break;
    case BedConfiguration::kMotorAlone:
      MotorAloneDerivatives(c, t, x, xdot);
      break;
  }
}

// ---- Discrete events ----------------------------------------------------------------------

const SensorParams& TestBed::SensorOf(const BedParams& p, int stream) {
  if (stream == kStreamLoadCell) return p.load_cell.sensor;
  const SensorSet& s = stream < kStreamsPerEma ? p.test.sensor : p.load.sensor;
  switch (stream % kStreamsPerEma) {
    case kStreamRamPosition:
      return s.ram_position;
    case kStreamMotorAngle:
      return s.motor_angle;
    case kStreamPhaseA:
    case kStreamPhaseB:
    case kStreamPhaseC:
      return s.phase_current;
    case kStreamBusVoltage:
      return s.bus_voltage;
    case kStreamBusCurrent:
      return s.bus_current;
    case kStreamWinding:
      return s.winding_temperature;
    default:
      return s.surface_temperature;
  }
}

[[gnu::always_inline]] inline double TestBed::SampleSensor(BedContext& c, int stream, int slot,
                                                          double truth) const {
  const SensorCoefficients& s = c.sensors[static_cast<std::size_t>(stream)];
  double y = truth;
  if (s.noise > 0.0) y += s.noise * c.sensor_noise[static_cast<std::size_t>(stream)].Next();
  y = Quantize(y, s.resolution, s.inv_resolution);
  return Fault(c, slot, c.time(), y);
}

void TestBed::CurrentLoop(int e, BedContext& c) const {
  const EmaParams& p = e == 0 ? c.params.test : c.params.load;
  const EmaConfig& cfg = e == 0 ? config_.test : config_.load;
  EmaDiscrete& d = c.ema[e];
  const double dt = period_current_;
  const double theta_e = c.derived[e].pole_pairs * d.motor_angle;
  double u[3];
  double e_k[3];
  // Back-EMF feed-forward from the drive's nominal motor model, measured speed and angle.
  double f_hat[3];
  double g[3];
  ShapesAndCommutation(cfg.back_emf, theta_e, f_hat, g);
  const double emf_scale = p.drive.emf_feedforward * c.nominal_ke[e] * d.omega_meas;
  for (int k = 0; k < 3; ++k) {
    const double ref = d.i_cmd * g[k];
    e_k[k] = ref - d.phase_current[k];
    u[k] = p.drive.current_kp * e_k[k] + d.xi_current[k] + emf_scale * f_hat[k];
  }
  const double hi = std::max({u[0], u[1], u[2]});
  const double lo = std::min({u[0], u[1], u[2]});
  const double cm = 0.5 * (hi + lo);
  const double span = hi - lo;
  const double vbus = p.drive.bus_voltage;
  const double scale = span > vbus ? vbus / span : 1.0;
  d.voltage_saturated = scale < 1.0;
  const double kaw = p.drive.current_ki / p.drive.current_kp;
  for (int k = 0; k < 3; ++k) {
    const double centred = u[k] - cm;
    const double applied = centred * scale;
    d.xi_current[k] += dt * (p.drive.current_ki * e_k[k] + kaw * (applied - centred));
    d.xi_current[k] = std::clamp(d.xi_current[k], -vbus, vbus);
    d.v[k] = Fault(c, e * kNumEmaSignals + kSigVoltageCommand, c.time(), applied);
  }
}

void TestBed::VelocityLoop(int e, BedContext& c) const {
  const EmaParams& p = e == 0 ? c.params.test : c.params.load;
  EmaDiscrete& d = c.ema[e];
  const double dt = period_velocity_;
  d.omega_meas = (d.motor_angle - d.theta_prev) / dt;
  d.theta_prev = d.motor_angle;
  const double limit = p.drive.current_limit;
  const bool torque_mode = (e == 0 && config_.test_mode == ControlMode::kTorque) || e == 1;
  double i_cmd = 0.0;
  if (torque_mode) {
    const double cmd = e == 0 ? c.master.position_cmd : d.i_demand;
    i_cmd = std::clamp(cmd, -limit, limit);
    d.speed_saturated = i_cmd != cmd;
  } else {
    const double err = d.omega_cmd - d.omega_meas;
    const double u = p.drive.speed_kp * err + d.xi_speed;
    i_cmd = std::clamp(u, -limit, limit);
    d.speed_saturated = i_cmd != u;
    // Conditional integration (anti-windup): freeze the integrator while saturated outward.
    if (!d.speed_saturated || (u > limit ? err < 0.0 : err > 0.0)) {
      d.xi_speed += dt * p.drive.speed_ki * err;
    }
    d.xi_speed = std::clamp(d.xi_speed, -limit, limit);
  }
  d.i_cmd = Fault(c, e * kNumEmaSignals + kSigCurrentCommand, c.time(), i_cmd);
  if (config_.fidelity == Fidelity::kReduced) {
    // The ideal current loop's voltage authority (1 = powered); faults on the voltage command
    // scale it.
    // The voltage-limit flag is evaluated when it is logged (DoCalcOutputs), from the state
    // then: the DC current follows the state continuously, unlike full fidelity's sampled loop.
    d.v[0] = Fault(c, e * kNumEmaSignals + kSigVoltageCommand, c.time(), 1.0);
  }
}

void TestBed::Master(BedContext& c) const {
  const double t = c.time();
  const BedParams& p = c.params;
  MasterDiscrete& m = c.master;
  const double dt = period_master_;
  double cmd_value = 0.0, cmd_rate_raw = 0.0, cmd_acc = 0.0;
  config_.command.Evaluate(t, &cmd_value, &cmd_rate_raw, &cmd_acc);
  m.position_cmd = Fault(c, kSigCmdPosition, t, cmd_value);
  m.load_cmd = Fault(c, kSigCmdLoad, t, config_.load_profile.Value(t));
  EmaDiscrete& dt_ema = c.ema[0];
  const double r_t = c.derived[0].tr.r;
  const bool position_mode = config_.test_mode == ControlMode::kPosition;
  const double cmd_rate = position_mode ? cmd_rate_raw : 0.0;
  double v_cmd = 0.0;
  switch (config_.test_mode) {
    case ControlMode::kPosition:
      v_cmd = p.master.position_kp * (m.position_cmd - dt_ema.ram_position) + cmd_rate;
      break;
    case ControlMode::kVelocity:
      v_cmd = m.position_cmd;
      break;
    case ControlMode::kTorque:
      v_cmd = 0.0;
      break;
  }
  v_cmd = std::clamp(v_cmd, -p.master.max_velocity, p.master.max_velocity);
  const double w_max = p.test.drive.max_speed;
  dt_ema.omega_cmd =
      Fault(c, kSigSpeedCommand, t, std::clamp(v_cmd / r_t, -w_max, w_max));
  if (config_.configuration == BedConfiguration::kTestBed) {
    // Force loop on the load EMA (torque mode): feed-forward of the commanded force through the
    // transmission and of the inertia torque to follow the test ram, PI on the load-cell error,
    // and damping of the load motor's speed error to the speed it should have.
    const EmaParams& lp = p.load;
    const EmaDerived& ld = c.derived[1];
    EmaDiscrete& le = c.ema[1];
    const double r_l = ld.tr.r;
    const bool follows = position_mode;
    const double v_ff = follows ? -cmd_rate : 0.0;
    const double a_ff = follows ? -cmd_acc : 0.0;
    const double w_ff = v_ff / r_l;
    // Pushing while extending = driving (1/eta_f); pushing while retracting = back-driven.
    const double eff = w_ff >= 0.0 ? 1.0 / ld.tr.eta_f : ld.tr.eta_b;
    const double tau_ff = r_l * m.load_cmd * eff +
                          (lp.motor.inertia + lp.ram.mass * r_l * r_l) * a_ff / r_l +
                          lp.bearing.coulomb * SmoothSign(w_ff / lp.bearing.smoothing_speed);
    const double err = m.load_cmd - m.load_cell;
    const double lim = lp.drive.current_limit;
    m.xi_force = std::clamp(m.xi_force + dt * p.master.force_ki * err, -lim, lim);
    le.i_demand = p.master.force_feedforward * tau_ff / ld.kt + p.master.force_kp * err +
                  m.xi_force + p.master.force_damping * (w_ff - le.omega_meas);
    le.omega_cmd = Fault(c, kNumEmaSignals + kSigSpeedCommand, t, w_ff);
  }
}

void TestBed::Commutate(BedContext& c) const {
  // Motor-alone open loop.
  const double t = c.time();
  EmaDiscrete& d = c.ema[0];
  const double vbus = c.params.test.drive.bus_voltage;
  c.master.load_cmd = Fault(c, kSigCmdLoad, t, config_.load_profile.Value(t));
  if (config_.motor_test_mode == MotorTestMode::kPhaseVoltages) {
    for (int k = 0; k < 3; ++k) {
      d.v[k] = Fault(c, kSigVoltageCommand, t, config_.phase_voltage[k].Value(t));
    }
    d.sector = -1;
    return;
  }
  const double theta_e = c.derived[0].pole_pairs * d.motor_angle;
  const double w = WrapAngle(theta_e - units::kPi / 6.0);
  // Sector s covers theta_e in [pi/6 + s pi/3, pi/6 + (s+1) pi/3).
  int sector = static_cast<int>(w / (units::kPi / 3.0));
  sector = std::clamp(sector, 0, 5);
  static constexpr int kPos[6] = {0, 0, 1, 1, 2, 2};
  static constexpr int kNeg[6] = {1, 2, 2, 0, 0, 1};
  auto& x = c.continuous_state();
  if (sector != d.sector) {
    const int j = kPos[sector], k = kNeg[sector];
    const int o = 3 - j - k;
    if (d.sector < 0) {
      x[kIa] = x[kIb] = x[kIc] = 0.0;
    } else {
      // The outgoing phase's current transfers to the incoming one (instant commutation).
      const double ij = x[kIa + j];
      const double ik = x[kIa + k];
      const double carried = std::fabs(ij) > std::fabs(ik) ? ij : -ik;
      x[kIa + j] = carried;
      x[kIa + k] = -carried;
      x[kIa + o] = 0.0;
    }
    d.sector = sector;
  }
  const double half = 0.5 * c.params.motor_test.duty * vbus;
  for (int k = 0; k < 3; ++k) d.v[k] = 0.0;
  d.v[kPos[sector]] = Fault(c, kSigVoltageCommand, t, half);
  d.v[kNeg[sector]] = Fault(c, kSigVoltageCommand, t, -half);
}

void TestBed::DoApplyEvent(int event_index, sim::Context& context) const {
  auto& c = static_cast<BedContext&>(context);
  const EventEntry& ev = event_entries_[static_cast<std::size_t>(event_index)];
  const int e = ev.ema;
  const double* x = c.continuous_state().data();
  const double* xe = x + e * kEmaStates;
  const EmaParams& p = e == 0 ? c.params.test : c.params.load;
  EmaDiscrete& d = c.ema[e];
  const int base = e * kNumEmaSignals;
  const int sbase = e * kStreamsPerEma;
  switch (ev.type) {
    case EventType::kParameterFaults:
      ApplyParameterFaults(c);
      break;
    case EventType::kSampleAngle:
      d.motor_angle = SampleSensor(c, sbase + kStreamMotorAngle, base + kSigMotorAngle,
                                   xe[kTheta]);
      break;
    case EventType::kSampleCurrents: {
      double i[3] = {xe[kIa], xe[kIb], xe[kIc]};
      if (config_.fidelity == Fidelity::kReduced &&
          config_.configuration != BedConfiguration::kMotorAlone) {
        ReducedCurrents(e, c, x, i);
      }
      for (int k = 0; k < 3; ++k) {
        d.phase_current[k] = SampleSensor(c, sbase + kStreamPhaseA + k, base + kSigPhaseACurrent + k,
                                          i[k]);
      }
      break;
    }
    case EventType::kSampleBus: {
      double i[3] = {xe[kIa], xe[kIb], xe[kIc]};
      double power = 0.0;
      if (config_.fidelity == Fidelity::kReduced &&
          config_.configuration != BedConfiguration::kMotorAlone) {
        // Quasi-static DC equivalent: P = R_path I^2 + ke_path I omega.
        const EmaDerived& dv = c.derived[e];
        const double thermal = 1.0 + p.motor.temperature_coefficient *
                                         (xe[kTw] - p.motor.reference_temperature);
        const double dc = ReducedDcCurrent(e, c, x);
        power = dv.r_path * thermal * dc * dc + dv.ke_path * dc * xe[kOmega];
      } else {
        for (int k = 0; k < 3; ++k) power += d.v[k] * i[k];
      }
      d.bus_voltage = SampleSensor(c, sbase + kStreamBusVoltage, base + kSigBusVoltage,
                                   p.drive.bus_voltage);
      d.bus_current = SampleSensor(c, sbase + kStreamBusCurrent, base + kSigBusCurrent,
                                   power / p.drive.bus_voltage);
      break;
    }
    case EventType::kSampleRamPosition:
      d.ram_position = SampleSensor(c, sbase + kStreamRamPosition, base + kSigRamPosition, xe[kX]);
      break;
    case EventType::kSampleTemperatures:
      d.winding_temperature = SampleSensor(c, sbase + kStreamWinding, base + kSigWindingTemperature,
                                           xe[kTw]);
      d.surface_temperature = SampleSensor(c, sbase + kStreamSurface, base + kSigSurfaceTemperature,
                                           xe[kTs]);
      break;
    case EventType::kSampleLoadCell:
      c.master.load_cell = SampleSensor(c, kStreamLoadCell, kSigLoadCell,
                                        LoadCellForce(c.params, x));
      break;
    case EventType::kMaster:
      Master(c);
      break;
    case EventType::kVelocityLoop:
      VelocityLoop(e, c);
      break;
    case EventType::kCurrentLoop:
      CurrentLoop(e, c);
      break;
    case EventType::kCommutation:
      Commutate(c);
      break;
  }
}

double TestBed::StoredEnergy(const BedContext& c, int e) const {
  const EmaParams& p = e == 0 ? c.params.test : c.params.load;
  const EmaDerived& d = c.derived[e];
  const double* xe = c.continuous_state().data() + e * kEmaStates;
  double energy = 0.5 * p.motor.inertia * xe[kOmega] * xe[kOmega];
  if (config_.configuration == BedConfiguration::kMotorAlone) {
    for (int k = 0; k < 3; ++k) energy += 0.5 * d.phase.l[k] * xe[kIa + k] * xe[kIa + k];
    return energy;
  }
  energy += 0.5 * p.ram.mass * xe[kV] * xe[kV] + EndStopEnergy(p.ram, xe[kX]);
  if (config_.fidelity == Fidelity::kFull) {
    for (int k = 0; k < 3; ++k) energy += 0.5 * d.phase.l[k] * xe[kIa + k] * xe[kIa + k];
    const double delta = d.tr.r * xe[kTheta] - (xe[kX] - p.ram.initial_position);
    energy += DrivetrainEnergy(p.screw, delta);
  }
  return energy;
}

void TestBed::DoCalcOutputs(const sim::Context& context, double* y) const {
  const auto& c = static_cast<const BedContext&>(context);
  const double* x = c.continuous_state().data();
  const bool motor_alone = config_.configuration == BedConfiguration::kMotorAlone;
  int o = 0;
  if (!motor_alone) y[o++] = c.master.position_cmd;
  y[o++] = c.master.load_cmd;
  if (config_.configuration == BedConfiguration::kTestBed) y[o++] = c.master.load_cell;
  y[o++] = config_.configuration == BedConfiguration::kTestBed ? LoadCellForce(c.params, x)
                                                               : c.master.load_cmd;
  for (int e = 0; e < num_emas(); ++e) {
    const EmaDiscrete& d = c.ema[e];
    const double* xe = x + e * kEmaStates;
    const EmaParams& p = e == 0 ? c.params.test : c.params.load;
    const EmaConfig& cfg = e == 0 ? config_.test : config_.load;
    if (!motor_alone) y[o++] = d.ram_position;
    if (cfg.encoder) y[o++] = d.motor_angle;
    y[o++] = d.phase_current[0];
    y[o++] = d.phase_current[1];
    y[o++] = d.phase_current[2];
    y[o++] = d.bus_voltage;
    y[o++] = d.bus_current;
    y[o++] = d.winding_temperature;
    y[o++] = d.surface_temperature;
    if (!motor_alone) {
      y[o++] = d.i_cmd;
      bool voltage_limited = d.voltage_saturated;
      if (config_.fidelity == Fidelity::kReduced) {
        const double actual = std::fabs(ReducedDcCurrent(e, c, x));
        voltage_limited = std::fabs(d.i_cmd) - actual > 1e-9 * (1.0 + std::fabs(d.i_cmd));
      }
      y[o++] = (d.speed_saturated || voltage_limited) ? 1.0 : 0.0;
      y[o++] = d.omega_cmd;
    }
    double i[3] = {xe[kIa], xe[kIb], xe[kIc]};
    if (config_.fidelity == Fidelity::kReduced && !motor_alone) ReducedCurrents(e, c, x, i);
    double f[3];
    const EmaDerived& dv = c.derived[e];
    BackEmfShapes(cfg.back_emf, dv.pole_pairs * xe[kTheta], f);
    double torque = 0.0;
    for (int k = 0; k < 3; ++k) torque += dv.phase.ke[k] * f[k] * i[k];
    (void)p;
    y[o++] = xe[kOmega];
    y[o++] = xe[kTheta];
    y[o++] = torque;
    y[o++] = i[0];
    y[o++] = i[1];
    y[o++] = i[2];
    y[o++] = xe[kTw];
    y[o++] = xe[kTs];
    if (!motor_alone) {
      y[o++] = xe[kX];
      y[o++] = xe[kV];
    }
    y[o++] = xe[kEElec];
    y[o++] = xe[kECopper];
    y[o++] = xe[kEFriction];
    y[o++] = xe[kEOutput];
    y[o++] = StoredEnergy(c, e);
  }
  for (int fi : fault_truth_) {
    y[o++] = config_.faults[static_cast<std::size_t>(fi)].Truth(c.time());
  }
}

}  // namespace emaphm::ema
