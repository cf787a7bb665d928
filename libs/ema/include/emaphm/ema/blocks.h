#pragma once
// The actuator's component equations as small inline functions over typed parameters, so the
// test bed can evaluate the whole plant without a virtual call per block and every block can be
// unit-tested directly against its equation. Units SI; angles in rad; speeds in rad/s.

#include <algorithm>
#include <cmath>

#include "emaphm/core/units.h"
#include "emaphm/core/waveforms.h"
#include "emaphm/ema/parameters.h"

namespace emaphm::ema {

/// Torque per DC-equivalent amp with the commutation above: 2 ke (six-step), 1.5 ke (sine).
inline double TorqueConstant(BackEmfShape shape, double ke) {
  return shape == BackEmfShape::kSinusoidal ? 1.5 * ke : 2.0 * ke;
}

/// Per-phase circuit constants. Turns-fraction scaling law (docs/model.md): a phase with a
/// fraction n of its turns effective has R = R0 n (1 + alpha (T_w - T_ref)), L = L0 n^2,
/// ke = ke0 n phi (phi = flux fraction).
struct PhaseConstants {
  double r[3];
  double l[3];
  double inv_l[3];
  double ke[3];
  double inv_sum_inv_l;  ///< 1 / sum_k (1 / L_k)
};

inline void ComputePhaseConstants(const MotorParams& m, double winding_temperature,
                                  PhaseConstants* out) {
  const double n[3] = {m.phase_a.turns_fraction, m.phase_b.turns_fraction,
                       m.phase_c.turns_fraction};
  const double thermal =
      1.0 + m.temperature_coefficient * (winding_temperature - m.reference_temperature);
  for (int k = 0; k < 3; ++k) {
    out->r[k] = m.resistance * n[k] * thermal;
    out->l[k] = m.inductance * n[k] * n[k];
    out->inv_l[k] = 1.0 / out->l[k];
    out->ke[k] = m.ke * n[k] * m.flux_fraction;
  }
  out->inv_sum_inv_l = 1.0 / (out->inv_l[0] + out->inv_l[1] + out->inv_l[2]);
}

struct MotorElectricalOutput {
  double di[3];        ///< [A/s]
  double torque;       ///< [N*m] electromagnetic
  double v_neutral;    ///< [V] star point w.r.t. the inverter mid-point
  double p_copper;     ///< [W] sum R_k i_k^2
  double p_input;      ///< [W] sum v_k i_k (electrical power into the motor terminals)
  double emf[3];       ///< [V]
};

/// Star-connected three-phase R-L circuits with back-EMF, no neutral wire:
///   v_k - v_n = R_k i_k + L_k di_k/dt + e_k,   e_k = ke_k omega f(p theta - 2 pi k / 3),
///   sum_k di_k/dt = 0  =>  v_n = sum_k (v_k - R_k i_k - e_k) / L_k / sum_k 1 / L_k,
///   torque = sum_k ke_k f_k i_k.
/// `shape_values` are f_k. `v` are terminal voltages w.r.t. the inverter mid-point.
/// `r_scale` multiplies every R_k (the winding-temperature factor), so the hot path does not copy
/// the constants to scale them.
inline void MotorElectrical(const PhaseConstants& c, double r_scale, const double v[3],
                            const double i[3], double omega, const double shape_values[3],
                            MotorElectricalOutput* out) {
  double num = 0.0;
  double drive[3];
  double r[3];
  for (int k = 0; k < 3; ++k) {
    r[k] = c.r[k] * r_scale;
    out->emf[k] = c.ke[k] * omega * shape_values[k];
    drive[k] = v[k] - r[k] * i[k] - out->emf[k];
    num += drive[k] * c.inv_l[k];
  }
  out->v_neutral = num * c.inv_sum_inv_l;
  out->torque = 0.0;
  out->p_copper = 0.0;
  out->p_input = 0.0;
  for (int k = 0; k < 3; ++k) {
    out->di[k] = (drive[k] - out->v_neutral) * c.inv_l[k];
    out->torque += c.ke[k] * shape_values[k] * i[k];
    out->p_copper += r[k] * i[k] * i[k];
    out->p_input += v[k] * i[k];
  }
}
inline void MotorElectrical(const PhaseConstants& c, const double v[3], const double i[3],
                            double omega, const double shape_values[3],
                            MotorElectricalOutput* out) {
  MotorElectrical(c, 1.0, v, i, omega, shape_values, out);
}

/// Time constant [s] with which the averaged cycle-by-cycle limiter returns a phase current that
/// has passed the clamp to it (its comparator acts within the PWM period; 50 us is half a
/// current-loop period, so the fixed 100 us step keeps it stable: h / tau = 2 < 2.78 for RK4).
inline constexpr double kClampTimeConstant = 5.0e-5;

/// Cycle-by-cycle current limit of the averaged inverter (the per-phase clamp, limit I_ph): a
/// phase whose current is at or beyond the limit, and not already returning to it at the rate
/// r_k = -(|i_k| - I_ph) sign(i_k) / tau, gets the terminal voltage that makes di_k/dt = r_k
/// (with the star point of MotorElectrical; a = 1/L_k, b = sum_{j != k} 1/L_j, d_j the drives
/// v_j - R_j i_j - e_j, so di_k/dt = a (b d_k - sum_{j != k} d_j / L_j) / (a + b)):
///   v_k = R_k i_k + e_k + sum_{j != k} (d_j / L_j) / b + r_k (a + b) / (a b),
/// bounded by the rails +-V/2 (beyond them the current cannot be held). At the limit (r_k = 0)
/// the current is held. Phases are taken in order, each against the voltages left by the
/// previous. Returns true if a phase was clamped; `v` is modified in place.
inline bool ClampPhaseVoltages(const PhaseConstants& c, double r_scale, const double i[3],
                               double omega, const double shape_values[3], double limit,
                               double half_bus, double v[3]) {
  bool clamped = false;
  for (int k = 0; k < 3; ++k) {
    if (std::fabs(i[k]) < limit) continue;
    double drive[3];
    double num = 0.0;
    for (int j = 0; j < 3; ++j) {
      drive[j] = v[j] - c.r[j] * r_scale * i[j] - c.ke[j] * omega * shape_values[j];
      num += drive[j] * c.inv_l[j];
    }
    const double di = (drive[k] - num * c.inv_sum_inv_l) * c.inv_l[k];
    const double sign = i[k] > 0.0 ? 1.0 : -1.0;
    const double rate = -(std::fabs(i[k]) - limit) * sign / kClampTimeConstant;
    if (di * sign <= rate * sign) continue;  // already returning fast enough
    double others = 0.0, b = 0.0;
    for (int j = 0; j < 3; ++j) {
      if (j == k) continue;
      others += drive[j] * c.inv_l[j];
      b += c.inv_l[j];
    }
    const double a = c.inv_l[k];
    const double target = v[k] - drive[k] + others / b + rate * (a + b) / (a * b);
    v[k] = std::clamp(target, -half_bus, half_bus);
    clamped = true;
  }
  return clamped;
}

/// Bearing friction torque opposing rotation:
///   tau = (coulomb + friction * tau_capacity) s(omega / omega_s) + viscous * omega.
/// The coefficients are precomputed once per parameter change (the derivative's hot path).
struct BearingCoefficients {
  double coulomb_total;        ///< coulomb + friction * tau_capacity [N*m]
  double inv_smoothing_speed;  ///< 1 / omega_s [s/rad]
  double viscous;              ///< [N*m*s/rad]
};
inline BearingCoefficients MakeBearingCoefficients(const BearingParams& b, double tau_capacity) {
  return {b.coulomb + b.friction * tau_capacity, 1.0 / b.smoothing_speed, b.viscous};
}
inline double BearingTorque(const BearingCoefficients& c, double omega) {
  return c.coulomb_total * SmoothSign(omega * c.inv_smoothing_speed) + c.viscous * omega;
}
inline double BearingTorque(const BearingParams& b, double tau_capacity, double omega) {
  return BearingTorque(MakeBearingCoefficients(b, tau_capacity), omega);
}

/// Gearbox + screw transmission. r = lead / (2 pi N) [m/rad] maps motor angle to nut travel.
/// Efficiencies: eta_f = eta_gear eta_screw_fwd (driving), eta_b = eta_gear eta_screw_bwd.
struct Transmission {
  double r;      ///< [m/rad]
  double eta_f;  ///< [1]
  double eta_b;  ///< [1]
  double inv_eta_f;            ///< 1 / eta_f
  double inv_smoothing_power;  ///< 1 / P_s [1/W], mode blending (ScrewParams::mode_smoothing_power)
};

inline Transmission MakeTransmission(const GearboxParams& g, const ScrewParams& s, bool gearbox) {
  const double ratio = gearbox ? g.ratio : 1.0;
  const double eta_g = gearbox ? g.efficiency : 1.0;
  const double eta_f = eta_g * s.efficiency_forward;
  return Transmission{s.lead / (kTwoPi * ratio), eta_f, eta_g * s.efficiency_backward,
                      1.0 / eta_f, 1.0 / s.mode_smoothing_power};
}

/// Motor-side torque that transmits the axial force F at the nut (F > 0 pushes the ram out):
///   tau = r F / eta_f   when the motor drives the load   (P = r F omega > 0),
///   tau = r F eta_b     when the load back-drives it     (P < 0),
/// blended smoothly by w = (1 + s(P / P_s)) / 2 so the loss r F omega (w/eta_f + (1-w) eta_b - 1)
/// stays continuous through zero power.
/// The blended efficiency factor k = w / eta_f + (1 - w) eta_b, so that tau = r F k
/// (k = (1/eta_f + eta_b) / 2 at zero power).
inline double TransmissionFactor(const Transmission& t, double force, double omega) {
  const double power = t.r * force * omega;
  const double w = 0.5 * (1.0 + SmoothSign(power * t.inv_smoothing_power));
  return w * t.inv_eta_f + (1.0 - w) * t.eta_b;
}
inline double TransmissionMotorTorque(const Transmission& t, double force, double omega) {
  return t.r * force * TransmissionFactor(t, force, omega);
}

/// Axial drivetrain force (screw on ram) with free play b (total) as a dead zone:
///   delta = r theta - x (nut wind-up), delta_e = delta - clamp(delta, -b/2, b/2),
///   F = k delta_e + c d(delta)/dt while in contact (delta_e != 0), else 0.
inline double DrivetrainForce(const ScrewParams& s, double delta, double delta_rate) {
  const double half = 0.5 * s.backlash;
  double de = 0.0;
  if (delta > half) {
    de = delta - half;
  } else if (delta < -half) {
    de = delta + half;
  } else {
    return 0.0;
  }
  return s.stiffness * de + s.damping * delta_rate;
}

/// Elastic energy stored in the drivetrain, 1/2 k delta_e^2.
inline double DrivetrainEnergy(const ScrewParams& s, double delta) {
  const double half = 0.5 * s.backlash;
  const double de = delta > half ? delta - half : (delta < -half ? delta + half : 0.0);
  return 0.5 * s.stiffness * de * de;
}

/// End-stop force on the ram (positive = pushing it back in):
///   x > x_max: F = max(0, k (x - x_max) + c v);  x < x_min: F = min(0, -k (x_min - x) + c v).
inline double EndStopForce(const RamParams& r, double x, double v) {
  if (x > r.stroke_max) return std::max(0.0, r.end_stop_stiffness * (x - r.stroke_max) +
                                                 r.end_stop_damping * v);
  if (x < r.stroke_min) return std::min(0.0, -r.end_stop_stiffness * (r.stroke_min - x) +
                                                 r.end_stop_damping * v);
  return 0.0;
}

inline double EndStopEnergy(const RamParams& r, double x) {
  const double pen = x > r.stroke_max ? x - r.stroke_max : (x < r.stroke_min ? r.stroke_min - x : 0.0);
  return 0.5 * r.end_stop_stiffness * pen * pen;
}

/// Two-node thermal network:
///   C_w dT_w/dt = P - (T_w - T_s) / R_ws
///   C_s dT_s/dt = (T_w - T_s) / R_ws - h A (T_s - T_a) - eps sigma A (T_s^4 - T_a^4)
/// The network's coefficients, precomputed once per parameter change.
struct ThermalCoefficients {
  double inv_r_ws;   ///< 1 / R_ws [W/K]
  double h_a;        ///< h A [W/K]
  double eps_sigma_a;  ///< eps sigma A [W/K^4]
  double inv_c_w;    ///< 1 / C_w [K/J]
  double inv_c_s;    ///< 1 / C_s [K/J]
};
inline ThermalCoefficients MakeThermalCoefficients(const ThermalParams& p) {
  return {1.0 / p.winding_to_surface, p.convection * p.area,
          p.emissivity * units::kStefanBoltzmann * p.area, 1.0 / p.winding_capacitance,
          1.0 / p.surface_capacitance};
}
inline void ThermalDerivatives(const ThermalCoefficients& c, double heat, double t_w, double t_s,
                               double t_ambient, double* dt_w, double* dt_s) {
  const double q_ws = (t_w - t_s) * c.inv_r_ws;
  const double t_s2 = t_s * t_s, t_a2 = t_ambient * t_ambient;
  const double q_out = c.h_a * (t_s - t_ambient) + c.eps_sigma_a * (t_s2 * t_s2 - t_a2 * t_a2);
  *dt_w = (heat - q_ws) * c.inv_c_w;
  *dt_s = (q_ws - q_out) * c.inv_c_s;
}
inline void ThermalDerivatives(const ThermalParams& p, double heat, double t_w, double t_s,
                               double t_ambient, double* dt_w, double* dt_s) {
  ThermalDerivatives(MakeThermalCoefficients(p), heat, t_w, t_s, t_ambient, dt_w, dt_s);
}

/// Sensor reading: y = q(x + sigma n) with q(u) = resolution * round(u / resolution), rounding
/// half away from zero (counts beyond +-9.2e18 are not representable and not expected).
/// `inv_resolution` = 1 / resolution, precomputed (SensorCoefficients) so sampling does not divide.
inline double Quantize(double u, double resolution, double inv_resolution) {
  if (!(resolution > 0.0)) return u;
  const double c = u * inv_resolution;
  // Round half away from zero; copysign keeps it branch-free (noise makes the sign random).
  return resolution * static_cast<double>(static_cast<long long>(c + std::copysign(0.5, c)));
}
inline double Quantize(double u, double resolution) {
  return Quantize(u, resolution, resolution > 0.0 ? 1.0 / resolution : 0.0);
}

struct SensorCoefficients {
  double noise;           ///< standard deviation [unit]
  double resolution;      ///< [unit], 0 = none
  double inv_resolution;  ///< 1 / resolution (0 if none)
};
inline SensorCoefficients MakeSensorCoefficients(const SensorParams& s) {
  return {s.noise, s.resolution, s.resolution > 0.0 ? 1.0 / s.resolution : 0.0};
}

}  // namespace emaphm::ema
