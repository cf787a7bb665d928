#pragma once
// Two-phase hybrid stepper motor and its current-regulated microstepping drive (docs/model.md,
// "Motor: two-phase hybrid stepper"). Inline blocks over typed parameters like blocks.h, so a
// rig model can evaluate them per step and each is tested against its equation. Units SI;
// rotor angle theta [rad], speed omega [rad/s]; electrical angle N_r theta.

#include <algorithm>
#include <cmath>
#include <string>

namespace emaphm::ema {

struct StepperParams {
  int rotor_teeth = 50;          ///< N_r (200 full steps per revolution, 1.8 deg)
  double resistance = 0.6;       ///< R per phase [ohm]
  double inductance = 5.5e-3;    ///< L per phase [H]
  double torque_constant = 0.65;  ///< k [N*m/A] = back-EMF constant [V*s/rad]
  double detent_torque = 0.1;    ///< T_d [N*m], amplitude of the 4 N_r-periodic cogging
  double rotor_inertia = 1.4e-4;  ///< J_r [kg*m^2]
  double rated_current = 5.0;    ///< I_rated [A] per phase (datasheet, two phases on)
  /// Holding torque with both phases at rated current (full step): sqrt(2) k I_rated [N*m].
  [[nodiscard]] double HoldingTorque() const { return std::sqrt(2.0) * torque_constant * rated_current; }
  /// L / R [s]: time constant of a locked phase.
  [[nodiscard]] double ElectricalTimeConstant() const { return inductance / resistance; }
  [[nodiscard]] bool IsValid(std::string* error) const;
};

/// Phase currents i_a, i_b [A] of the microstepping drive for amplitude I and commanded rotor
/// angle theta_c: i_a = I cos(N_r theta_c), i_b = I sin(N_r theta_c).
struct PhasePair {
  double a = 0.0;
  double b = 0.0;
};
inline PhasePair MicrostepCurrents(const StepperParams& m, double amplitude, double theta_cmd) {
  const double phi = m.rotor_teeth * theta_cmd;
  return {amplitude * std::cos(phi), amplitude * std::sin(phi)};
}

/// Back-EMF [V]: e_a = -k omega sin(N_r theta), e_b = k omega cos(N_r theta).
inline PhasePair StepperBackEmf(const StepperParams& m, double theta, double omega) {
  const double phi = m.rotor_teeth * theta;
  return {-m.torque_constant * omega * std::sin(phi), m.torque_constant * omega * std::cos(phi)};
}

/// Electromagnetic torque [N*m] T_e = -k i_a sin(N_r theta) + k i_b cos(N_r theta) (so that
/// e . i = T_e omega) plus the detent torque -T_d sin(4 N_r theta). With the microstep currents
/// this is T = -k I sin(N_r (theta - theta_c)) - T_d sin(4 N_r theta).
inline double StepperTorque(const StepperParams& m, const PhasePair& i, double theta) {
  const double phi = m.rotor_teeth * theta;
  return m.torque_constant * (-i.a * std::sin(phi) + i.b * std::cos(phi)) -
         m.detent_torque * std::sin(4.0 * phi);
}

/// Phase circuits v = R i + L di/dt + e: returns di/dt [A/s].
inline PhasePair StepperCurrentRates(const StepperParams& m, const PhasePair& v,
                                     const PhasePair& i, const PhasePair& emf) {
  const double inv_l = 1.0 / m.inductance;
  return {(v.a - m.resistance * i.a - emf.a) * inv_l, (v.b - m.resistance * i.b - emf.b) * inv_l};
}

/// The drive: a proportional-plus-feedforward current regulator per phase (averaged, no PWM
/// ripple) on a bus V_bus: v = clamp(R i* + e + K (i* - i), -V_bus, V_bus) with K = L omega_c,
/// omega_c the current-loop bandwidth. While the bus is not saturated
/// di/dt = omega_c (i* - i): each phase follows its reference with the lag 1 / omega_c.
struct StepperDriveParams {
  double bus_voltage = 48.0;        ///< V_bus [V] (H-bridge per phase: +-V_bus at the terminals)
  double current_bandwidth = 1.0e4;  ///< omega_c [rad/s]
  double run_current = 5.0;          ///< I [A] microstep amplitude
  double quiescent_power = 4.0;      ///< P_q [W] logic and gate drive
  double efficiency = 0.92;          ///< eta_d [1] of the power stage
  /// Supply-current limit [A]: the drive lowers its phase amplitude so that the supply current
  /// does not exceed it (0 = none).
  double supply_current_limit = 0.0;
  [[nodiscard]] bool IsValid(std::string* error) const;
};

inline PhasePair StepperDriveVoltages(const StepperParams& m, const StepperDriveParams& d,
                                      const PhasePair& i_ref, const PhasePair& i,
                                      const PhasePair& emf) {
  const double gain = m.inductance * d.current_bandwidth;
  auto phase = [&](double ref, double cur, double e) {
    return std::clamp(m.resistance * ref + e + gain * (ref - cur), -d.bus_voltage, d.bus_voltage);
  };
  return {phase(i_ref.a, i.a, emf.a), phase(i_ref.b, i.b, emf.b)};
}

/// Drive supply current [A] by power balance: i_s = (P_q + max(v . i, 0) / eta_d) / V_bus
/// (power returned by the motor is dissipated in the bus, not fed back to the supply).
inline double StepperSupplyCurrent(const StepperDriveParams& d, double terminal_power) {
  return (d.quiescent_power + std::max(terminal_power, 0.0) / d.efficiency) / d.bus_voltage;
}

/// Terminal power v . i [W] of the ideal current-regulated phases (i = i*, amplitude I):
/// R I^2 + L I dI/dt + T_e omega, with T_e omega = e . i.
inline double StepperIdealTerminalPower(const StepperParams& m, double amplitude,
                                        double amplitude_rate, double electromagnetic_power) {
  return m.resistance * amplitude * amplitude + m.inductance * amplitude * amplitude_rate +
         electromagnetic_power;
}

/// Static torque-angle curve of a phase amplitude I: T(dtheta) = -k I sin(N_r dtheta) with
/// dtheta = theta - theta_c (no detent); the peak (pull-out) torque is k I.
inline double StaticTorque(const StepperParams& m, double amplitude, double dtheta) {
  return -m.torque_constant * amplitude * std::sin(m.rotor_teeth * dtheta);
}

}  // namespace emaphm::ema
