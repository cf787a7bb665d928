// The test bed's discrete events: sensor sampling (noise, quantization, signal faults), the
// digital controllers (controllers.h) with the faults on their outputs, and the motor-alone
// commutation.
#include <algorithm>
#include <cmath>

#include "emaphm/ema/controllers.h"
#include "emaphm/ema/test_bed.h"
#include "test_bed_internal.h"

namespace emaphm::ema {

using namespace internal;

[[gnu::always_inline]] inline double TestBed::SampleSensor(BedContext& c, int stream, int slot,
                                                          double truth) const {
  const SensorCoefficients& s = c.sensors[static_cast<std::size_t>(stream)];
  double y = truth;
  if (s.noise > 0.0) y += s.noise * c.sensor_noise[static_cast<std::size_t>(stream)].Next();
  y = Quantize(y, s.resolution, s.inv_resolution);
  return Fault(c, slot, c.time(), y);
}

void TestBed::DriveStatus(int e, BedContext& c) const {
  EmaDiscrete& d = c.ema[e];
  const EmaParams& p = EmaOf(c.params, e);
  const double* x = c.continuous_state().data();
  const double vbus = x[e * kEmaStates + kVbus];
  double i[3] = {d.phase_current[0], d.phase_current[1], d.phase_current[2]};
  if (config_.fidelity == Fidelity::kReduced && p.drive.trip_current > 0.0) {
    ReducedCurrents(config_, c, e, x, i);
  }
  d.enabled = DriveProtectionStep(p.drive, c.time(), vbus, i, &d.protection);
  const double on = p.supply.chopper_threshold;
  d.chopper_on = on > 0.0 && (vbus > on || (d.chopper_on && vbus > on - p.supply.chopper_hysteresis));
}

void TestBed::CurrentLoop(int e, BedContext& c) const {
  EmaDiscrete& d = c.ema[e];
  const EmaParams& p = EmaOf(c.params, e);
  DriveStatus(e, c);
  const double vbus = c.continuous_state()[static_cast<std::size_t>(e * kEmaStates + kVbus)];
  const CurrentLoopOutput o = CurrentLoopCompute(
      p.drive, EmaOf(config_, e).back_emf, vbus, c.nominal_ke[e], d.i_cmd, d.phase_current,
      d.omega_meas,
      EmaOf(config_, e).encoder ? c.derived[e].pole_pairs * d.motor_angle
                                : HallAngle(d.hall, c.derived[e].pole_pairs, c.time()),
      d.current);
  d.voltage_saturated = o.saturated;
  const int signal = e * kNumEmaSignals + kSigVoltageCommand;
  bool commanded = false, output = false;
  for (int k = 0; k < 3; ++k) {
    // A disabled inverter ties the terminals together (zero vector); the rails bound the rest.
    d.v[k] = d.enabled ? std::clamp(Fault(c, signal, c.time(), o.v[k]), -0.5 * vbus, 0.5 * vbus)
                       : 0.0;
    d.m[k] = vbus > 0.0 ? d.v[k] / vbus : 0.0;
    commanded = commanded || o.v[k] != 0.0;
    output = output || d.v[k] != 0.0;
  }
  // No authority: locked out, tripped, or an output held at zero against a non-zero command
  // (the drive sees its gates disabled). Then the integrators stop (output lost) or restart
  // from zero (inverter disabled); with authority they integrate against the drive's own
  // limiter (a partial gain on the output is invisible to it, and the PI compensates it).
  d.authority = d.enabled && (output || !commanded);
  if (!d.enabled) {
    d.current = CurrentLoopState{};
  } else if (d.authority) {
    CurrentLoopIntegrate(p.drive, period_current_, vbus, o, o.v, &d.current);
  }
}

void TestBed::VelocityLoop(int e, BedContext& c) const {
  EmaDiscrete& d = c.ema[e];
  // The load EMA and the test EMA in torque mode take a current demand.
  const bool current_mode = (e == 0 && config_.test_mode == ControlMode::kTorque) || e == 1;
  const double demand = e == 0 ? c.master.position_cmd : d.i_demand;
  const bool reduced = config_.fidelity == Fidelity::kReduced;
  if (reduced) {
    ReducedSupplyStep(e, c);
    DriveStatus(e, c);
  }
  // Without authority (output lost or inverter disabled) the speed integrator holds its
  // pre-outage value: nothing winds up during an outage, and the restore starts from the torque
  // that held the load before it.
  const double xi_held = d.velocity.xi;
  const DriveParams& drive = EmaOf(c.params, e).drive;
  const VelocityLoopOutput out =
      EmaOf(config_, e).encoder || reduced
          ? VelocityLoopStep(drive, period_velocity_, d.motor_angle, current_mode, d.omega_cmd,
                             demand, &d.velocity)
          : VelocityLoopFromSpeed(drive, period_velocity_, d.hall.omega, current_mode,
                                  d.omega_cmd, demand, &d.velocity);
  if (!d.authority) d.velocity.xi = xi_held;
  d.omega_meas = out.omega_meas;
  d.speed_saturated = out.saturated;
  d.i_cmd = Fault(c, e * kNumEmaSignals + kSigCurrentCommand, c.time(), out.i_cmd);
  if (reduced) {
    // The ideal current loop's voltage authority as a fraction of the bus: the line voltage
    // the inverter delivers at full command, (F(V/2) - F(-V/2)) / V, F the faults on the
    // phase-voltage command in volts (as in full fidelity: a gain scales it, a common-mode bias
    // or drift leaves it). The voltage-limit flag is evaluated when it is logged
    // (DoCalcOutputs), from the state then: the DC current follows the state continuously.
    const double vbus = c.continuous_state()[static_cast<std::size_t>(e * kEmaStates + kVbus)];
    const int signal = e * kNumEmaSignals + kSigVoltageCommand;
    const double t = c.time();
    const double hi = std::clamp(Fault(c, signal, t, 0.5 * vbus), -0.5 * vbus, 0.5 * vbus);
    const double lo = std::clamp(Fault(c, signal, t, -0.5 * vbus), -0.5 * vbus, 0.5 * vbus);
    d.v[0] = d.enabled && vbus > 0.0 ? (hi - lo) / vbus : 0.0;
    d.authority = d.enabled && d.v[0] != 0.0;
  }
}

void TestBed::ReducedSupplyStep(int e, BedContext& c) const {
  // Over one step h with the inverter's current i held: the linear node
  //   C dV/dt = G (V_s - V) - i - G_b V   (G = a / R_s while the diode conducts, else 0)
  // integrated exactly, V+ = V_inf + (V - V_inf) exp(-h G_t / C), G_t = G + G_b + G_ch.
  const EmaParams& p = EmaOf(c.params, e);
  const EmaDerived& dv = c.derived[e];
  double* x = c.continuous_state().data();
  double* xe = x + e * kEmaStates;
  const double v = xe[kVbus];
  const double v_s = p.drive.bus_voltage;
  const double thermal = ThermalFactor(p.motor, xe[kTw]);
  const double dc = ReducedDcCurrent(config_, c, e, x);
  const double power = dv.r_path * thermal * dc * dc + dv.ke_path * dc * xe[kOmega];
  const double i_inv = v > 1e-6 ? power / v : 0.0;
  const double h = period_velocity_;
  const int chopper = c.ema[e].chopper_on ? 1 : 0;
  const double g_ch = chopper ? dv.inv_r_chopper : 0.0;
  auto advance = [&](int source) {
    const double g = source ? dv.inv_r_source : 0.0;
    const double v_inf = (g * v_s - i_inv) / (g + dv.inv_r_bleed + g_ch);
    return v_inf + (v - v_inf) * dv.link_decay[source][chopper];
  };
  double next = advance(v < v_s ? 1 : 0);
  if (next > v_s && v < v_s) next = std::max(advance(0), v_s);
  next = std::max(next, 0.0);
  const double mid = 0.5 * (v + next);
  const double i_s = mid < v_s ? (v_s - mid) * dv.inv_r_source : 0.0;
  xe[kVbus] = next;
  xe[kESource] += h * v_s * i_s;
  xe[kESupplyLoss] += h * ((v_s - mid) * i_s + mid * mid * dv.inv_r_bleed);
  xe[kEChopper] += h * mid * mid * g_ch;
}

void TestBed::Master(BedContext& c) const {
  const double t = c.time();
  const BedParams& p = c.params;
  MasterDiscrete& m = c.master;
  double cmd_value = 0.0, cmd_rate_raw = 0.0, cmd_acc = 0.0;
  config_.command.Evaluate(t, &cmd_value, &cmd_rate_raw, &cmd_acc);
  m.position_cmd = Fault(c, kSigCmdPosition, t, cmd_value);
  m.load_cmd = Fault(c, kSigCmdLoad, t, config_.load_profile.Value(t));
  const bool position_mode = config_.test_mode == ControlMode::kPosition;
  EmaDiscrete& test = c.ema[0];
  double reference = m.position_cmd, cmd_rate = 0.0;
  if (position_mode) {
    const RejoinOutput ref = RejoinStep(p.master, period_master_, test.authority, m.position_cmd,
                                        cmd_rate_raw, cmd_acc, test.ram_position,
                                        test.omega_meas * c.derived[0].tr.r, &m.rejoin);
    reference = ref.reference;
    cmd_rate = ref.rate;
    cmd_acc = ref.acceleration;
  }
  test.omega_cmd = Fault(c, kSigSpeedCommand, t,
                         PositionLoopStep(p.master, config_.test_mode, c.derived[0].tr.r,
                                          p.test.drive.max_speed, reference, cmd_rate,
                                          test.ram_position));
  if (config_.configuration == BedConfiguration::kTestBed) {
    // The load ram follows the test ram's commanded motion (position mode), mirrored.
    EmaDiscrete& load = c.ema[1];
    const double v_ff = position_mode ? -cmd_rate : 0.0;
    const double a_ff = position_mode ? -cmd_acc : 0.0;
    const ForceLoopOutput out =
        ForceLoopStep(p.master, p.load, c.derived[1].tr, c.derived[1].kt, period_master_,
                      m.load_cmd, m.load_cell, v_ff, a_ff, load.omega_meas, &m.force);
    load.i_demand = out.i_demand;
    load.omega_cmd = Fault(c, kNumEmaSignals + kSigSpeedCommand, t, out.omega_ff);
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
  const int sector = SixStepSector(c.derived[0].pole_pairs * d.motor_angle);
  auto& x = c.continuous_state();
  if (sector != d.sector) {
    const int j = kSixStepHigh[sector], k = kSixStepLow[sector];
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
  d.v[kSixStepHigh[sector]] = Fault(c, kSigVoltageCommand, t, half);
  d.v[kSixStepLow[sector]] = Fault(c, kSigVoltageCommand, t, -half);
}

void TestBed::SampleHalls(int e, BedContext& c) const {
  // Three Hall sensors: the six-step sector of the electrical angle (lead by the Hall offset);
  // signal faults act on the sector number, which the drive reads rounded, modulo 6.
  EmaDiscrete& d = c.ema[e];
  const double* xe = c.continuous_state().data() + e * kEmaStates;
  const double pole_pairs = c.derived[e].pole_pairs;
  const double t = c.time();
  const double angle = pole_pairs * xe[kTheta] + EmaOf(c.params, e).sensor.hall_offset;
  const int truth = SixStepSector(angle);
  const double y = Fault(c, e * kNumEmaSignals + kSigHallSector, t, truth);
  const long rounded = std::lround(std::isfinite(y) ? y : 0.0);
  const int sector = static_cast<int>(((rounded % 6) + 6) % 6);
  // The drive's capture timer dates an edge where the angle crossed the sector boundary
  // between the two samples (linear in the angle), not at the sample that sees it.
  double t_capture = t;
  if (sector == truth && sector != d.hall.sector && d.hall.sector >= 0) {
    const bool up = sector == (d.hall.sector + 1) % 6;
    const double boundary = units::kPi / 6.0 + (up ? sector : sector + 1) * units::kPi / 3.0;
    const double now = std::remainder(angle - boundary, kTwoPi);
    const double before = std::remainder(d.hall_angle - boundary, kTwoPi);
    if (now != before && (now >= 0.0) != (before >= 0.0)) {
      t_capture = t - period_angle_ * now / (now - before);
    }
  }
  d.hall_angle = angle;
  d.hall_sector = sector;
  (void)HallSpeedStep(pole_pairs, t, t_capture, sector, &d.hall);
}

void TestBed::DoApplyEvent(int event_index, sim::Context& context) const {
  auto& c = static_cast<BedContext&>(context);
  const EventEntry& ev = event_entries_[static_cast<std::size_t>(event_index)];
  const int e = ev.ema;
  const double* x = c.continuous_state().data();
  const double* xe = x + e * kEmaStates;
  const EmaParams& p = EmaOf(c.params, e);
  EmaDiscrete& d = c.ema[e];
  const int base = e * kNumEmaSignals;
  const int sbase = e * kStreamsPerEma;
  switch (ev.type) {
    case EventType::kParameterFaults:
      ApplyParameterFaults(c);
      break;
    case EventType::kSampleAngle:
      // Reduced fidelity's 2 ms step cannot resolve the Hall edges (a sector lasts 1.3 ms at
      // 200 rad/s): there the drive keeps the angle sensor, and the Halls are only logged.
      if (EmaOf(config_, e).encoder || config_.configuration == BedConfiguration::kMotorAlone ||
          config_.fidelity == Fidelity::kReduced) {
        d.motor_angle = SampleSensor(c, sbase + kStreamMotorAngle, base + kSigMotorAngle,
                                     xe[kTheta]);
      }
      if (!EmaOf(config_, e).encoder && config_.configuration != BedConfiguration::kMotorAlone) {
        SampleHalls(e, c);
      }
      break;
    case EventType::kSampleCurrents: {
      double i[3] = {xe[kIa], xe[kIb], xe[kIc]};
      if (config_.fidelity == Fidelity::kReduced &&
          config_.configuration != BedConfiguration::kMotorAlone) {
        ReducedCurrents(config_, c, e, x, i);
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
        const double thermal = ThermalFactor(p.motor, xe[kTw]);
        const double dc = ReducedDcCurrent(config_, c, e, x);
        power = dv.r_path * thermal * dc * dc + dv.ke_path * dc * xe[kOmega];
      } else if (config_.configuration == BedConfiguration::kMotorAlone) {
        for (int k = 0; k < 3; ++k) power += d.v[k] * i[k];
      } else {
        for (int k = 0; k < 3; ++k) power += d.m[k] * i[k] * xe[kVbus];
      }
      const double vbus = xe[kVbus];
      d.bus_voltage = SampleSensor(c, sbase + kStreamBusVoltage, base + kSigBusVoltage, vbus);
      d.bus_current = SampleSensor(c, sbase + kStreamBusCurrent, base + kSigBusCurrent,
                                   vbus > 1e-6 ? power / vbus : 0.0);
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
                                        LoadCellForceOf(c, x));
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

}  // namespace emaphm::ema
