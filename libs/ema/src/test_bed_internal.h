#pragma once
// Shared by the test bed's sources (test_bed*.cc): signal names, sensor-stream indices, and the
// reduced model's DC-equivalent current and load-cell force, inline because the derivative,
// the samplers and the outputs all evaluate them.

#include <algorithm>
#include <cmath>

#include "emaphm/ema/test_bed.h"

namespace emaphm::ema::internal {

inline constexpr const char* kEmaPrefix[2] = {"test", "load"};

struct EmaSignalSpec {
  const char* suffix;
  const char* unit;
  const char* description;
};
inline constexpr EmaSignalSpec kEmaSignalSpecs[kNumEmaSignals] = {
    {"sensor.ram_position", "m", "LVDT ram position"},
    {"sensor.motor_angle", "rad", "motor angle sensor (encoder/resolver)"},
    {"sensor.phase_a_current", "A", "phase A current sensor"},
    {"sensor.phase_b_current", "A", "phase B current sensor"},
    {"sensor.phase_c_current", "A", "phase C current sensor"},
    {"sensor.bus_voltage", "V", "DC bus voltage sensor"},
    {"sensor.bus_current", "A", "DC bus current sensor"},
    {"sensor.winding_temperature", "K", "winding thermocouple"},
    {"sensor.surface_temperature", "K", "motor surface thermocouple"},
    {"drive.voltage_command", "V", "inverter phase-voltage command (gain 0 = drive output disabled)"},
    {"drive.current_command", "A", "DC-equivalent current command after limiting"},
    {"drive.speed_command", "rad/s", "motor speed command to the velocity loop"},
    {"sensor.hall_sector", "1", "Hall sensors' six-step sector 0-5 (encoder: false; faults are rounded and wrapped)"},
};

// Sensor noise stream index per EMA: one per sensor channel.
enum SensorStream : int {
  kStreamRamPosition, kStreamMotorAngle, kStreamPhaseA, kStreamPhaseB, kStreamPhaseC,
  kStreamBusVoltage, kStreamBusCurrent, kStreamWinding, kStreamSurface, kStreamsPerEma
};
inline constexpr int kStreamLoadCell = 2 * kStreamsPerEma;

inline const EmaParams& EmaOf(const BedParams& p, int e) { return e == 0 ? p.test : p.load; }
inline const EmaConfig& EmaOf(const BedConfig& c, int e) { return e == 0 ? c.test : c.load; }

/// Winding resistance factor 1 + alpha (T_w - T_ref).
inline double ThermalFactor(const MotorParams& m, double winding_temperature) {
  return 1.0 + m.temperature_coefficient * (winding_temperature - m.reference_temperature);
}

// Reduced fidelity's DC-equivalent current: the command, clamped to what the voltage the bus
// leaves over the path's back-EMF can drive, |R_path I + ke_path omega| <= V (six-step
// line-line; sinusoidal: path quantities are 1.5x phase ones and the phase-peak limit is
// V / sqrt(3)). The path constants are averaged over the commutation sectors (equal to the
// instantaneous ones for a symmetric motor; for an asymmetric one the 2 ms step could not
// resolve the sector ripple anyway). `vbus` is the DC-link voltage and `voltage_gain` the
// fraction of it the inverter can apply, (F(V/2) - F(-V/2)) / V with F the faults on the
// phase-voltage command (1 = unfaulted, 0 = output disabled or drive locked out); with none,
// the windings are shorted through the inverter and carry the back-EMF current. The command
// is first limited by the per-phase clamp (|g_k| <= 1, so |I| <= I_ph keeps every phase inside).
inline double DcCurrent(const EmaDerived& d, const EmaParams& p, bool sinusoidal, double vbus,
                        double voltage_gain, double i_cmd_raw, double thermal, double omega) {
  const double i_cmd = std::clamp(i_cmd_raw, -p.drive.phase_current_limit,
                                  p.drive.phase_current_limit);
  const double r_path = d.r_path * thermal;
  if (!(r_path > 0.0)) return i_cmd;
  const double kSineLimit = 1.5 / std::sqrt(3.0);  // folded at compile time
  const double v_avail = std::fabs(vbus * voltage_gain) * (sinusoidal ? kSineLimit : 1.0);
  const double emf = d.ke_path * omega;
  // The voltage the command needs; divide only when it exceeds what is available.
  const double needed = r_path * i_cmd + emf;
  if (v_avail == 0.0) return -emf / r_path;
  if (needed > v_avail) return (v_avail - emf) / r_path;
  if (needed < -v_avail) return (-v_avail - emf) / r_path;
  return i_cmd;
}

/// DcCurrent of EMA e for the state x (reduced fidelity).
inline double ReducedDcCurrent(const BedConfig& cfg, const BedContext& c, int e, const double* x) {
  const EmaParams& p = EmaOf(c.params, e);
  const double* xe = x + e * kEmaStates;
  return DcCurrent(c.derived[e], p, EmaOf(cfg, e).back_emf == BackEmfShape::kSinusoidal,
                   xe[kVbus], c.ema[e].v[0], c.ema[e].i_cmd, ThermalFactor(p.motor, xe[kTw]),
                   xe[kOmega]);
}

/// The phase currents I g_k(theta) of the reduced model (for sensors and outputs).
inline void ReducedCurrents(const BedConfig& cfg, const BedContext& c, int e, const double* x,
                            double i[3]) {
  const double dc = ReducedDcCurrent(cfg, c, e, x);
  double g[3];
  CommutationValues(EmaOf(cfg, e).back_emf, c.derived[e].pole_pairs * x[e * kEmaStates + kTheta], g);
  for (int k = 0; k < 3; ++k) i[k] = dc * g[k];
}

/// F_lc = k_lc (x_t + x_l - x_t0 - x_l0) + c_lc (v_t + v_l), compression positive.
inline double LoadCellForceOf(const BedContext& c, const double* x) {
  const double* xt = x;
  const double* xl = x + kEmaStates;
  return c.params.load_cell.stiffness * (xt[kX] + xl[kX] - c.load_cell_zero) +
         c.params.load_cell.damping * (xt[kV] + xl[kV]);
}

}  // namespace emaphm::ema::internal
