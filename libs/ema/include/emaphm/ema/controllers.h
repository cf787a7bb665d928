#pragma once
// The digital controllers of the drives and of the test bed's master, as blocks like blocks.h:
// free functions over typed parameters (parameters.h), a discrete-state struct and a sample,
// each applying one step of its difference equation. The test bed calls them from its events
// and applies signal faults to what they output; libs/ema/test/controllers_test.cc checks each
// against hand-computed steps. Units SI; T is the loop's sample period [s].

#include <algorithm>
#include <array>
#include <cmath>

#include "emaphm/core/enum_names.h"
#include "emaphm/core/waveforms.h"
#include "emaphm/ema/blocks.h"
#include "emaphm/ema/parameters.h"

namespace emaphm::ema {

/// What the test EMA's drive is commanded in: ram position (through the master's position
/// loop), ram velocity, or DC-equivalent current (the velocity loop only limits it).
enum class ControlMode { kPosition, kVelocity, kTorque };
constexpr auto EnumNames(ControlMode) {
  return std::array{EnumEntry{ControlMode::kPosition, "position"},
                    EnumEntry{ControlMode::kVelocity, "velocity"},
                    EnumEntry{ControlMode::kTorque, "torque"}};
}

// ---- Current loop (per phase, PI with back-EMF feed-forward and bus saturation) ------------

struct CurrentLoopState {
  double xi[3] = {0.0, 0.0, 0.0};  ///< PI integrators [V]
};

/// What one current-loop sample computes before the inverter applies it.
struct CurrentLoopOutput {
  double v[3] = {0, 0, 0};  ///< terminal voltages to apply [V] (bus-limited, phase-clamped)
  double e[3] = {0, 0, 0};  ///< current errors [A]
  double u[3] = {0, 0, 0};  ///< PI outputs with the common mode removed, unlimited [V]
  bool saturated = false;   ///< the bus limited the span (s < 1)
};

/// One sample of the current loop, with DriveParams kp, ki, w = emf_feedforward and V the bus
/// voltage at the sample:
///   e_k = I* g_k(th) - i_k                   (g: commutation, th = measured electrical angle)
///   u_k = kp e_k + xi_k + w ke_nom w_meas f_k(th)          (f: back-EMF shape)
///   c = (max u + min u) / 2,  s = min(1, V / (max u - min u))  (common mode out, bus limit)
///   v_k = s (u_k - c)
/// The integrators are not touched: CurrentLoopIntegrate does it with the voltage actually
/// applied (after faults on the command and the drive's enable). The per-phase current clamp is
/// the inverter's, in continuous time (ClampPhaseVoltages, blocks.h).
inline CurrentLoopOutput CurrentLoopCompute(const DriveParams& p, BackEmfShape shape,
                                            double vbus, double ke_nominal, double i_cmd,
                                            const double i_meas[3], double omega_meas,
                                            double theta_e, const CurrentLoopState& s) {
  CurrentLoopOutput o;
  double f_hat[3];
  double g[3];
  ShapesAndCommutation(shape, theta_e, f_hat, g);
  const double emf_scale = p.emf_feedforward * ke_nominal * omega_meas;
  double raw[3];
  for (int k = 0; k < 3; ++k) {
    o.e[k] = i_cmd * g[k] - i_meas[k];
    raw[k] = p.current_kp * o.e[k] + s.xi[k] + emf_scale * f_hat[k];
  }
  const double hi = std::max({raw[0], raw[1], raw[2]});
  const double lo = std::min({raw[0], raw[1], raw[2]});
  const double cm = 0.5 * (hi + lo);
  const double span = hi - lo;
  const double scale = span > vbus ? vbus / span : 1.0;
  o.saturated = scale < 1.0;
  for (int k = 0; k < 3; ++k) {
    o.u[k] = raw[k] - cm;
    o.v[k] = o.u[k] * scale;
  }
  return o;
}

/// The integrators' update by back-calculation on the voltage the drive's limiter applies, v_a
/// (CurrentLoopOutput::v, the bus saturation):
///   xi_k+ = clamp(xi_k + T (ki e_k + (ki / kp) (v_a,k - u_k)), -V, V)
/// The test bed does not call it while the drive has no authority (TestBed::CurrentLoop).
inline void CurrentLoopIntegrate(const DriveParams& p, double period, double vbus,
                                 const CurrentLoopOutput& o, const double v_applied[3],
                                 CurrentLoopState* s) {
  const double kaw = p.current_ki / p.current_kp;
  for (int k = 0; k < 3; ++k) {
    s->xi[k] += period * (p.current_ki * o.e[k] + kaw * (v_applied[k] - o.u[k]));
    s->xi[k] = std::clamp(s->xi[k], -vbus, vbus);
  }
}

/// CurrentLoopCompute and CurrentLoopIntegrate with the computed voltages applied, on the bus
/// p.bus_voltage. Returns true while the bus saturates. v[] are the terminal voltages [V].
inline bool CurrentLoopStep(const DriveParams& p, BackEmfShape shape, double period,
                            double ke_nominal, double i_cmd, const double i_meas[3],
                            double omega_meas, double theta_e, CurrentLoopState* s, double v[3]) {
  const CurrentLoopOutput o = CurrentLoopCompute(p, shape, p.bus_voltage, ke_nominal, i_cmd,
                                                 i_meas, omega_meas, theta_e, *s);
  CurrentLoopIntegrate(p, period, p.bus_voltage, o, o.v, s);
  for (int k = 0; k < 3; ++k) v[k] = o.v[k];
  return o.saturated;
}

// ---- Drive protection: undervoltage lockout and over-current trip ---------------------------

struct DriveProtectionState {
  bool undervoltage = false;  ///< locked out by a low bus
  double trip_until = -1.0;   ///< [s] the over-current trip holds the inverter off until then
  bool tripped = false;
};

/// One sample of the drive's protection at time t, bus voltage V and measured phase currents:
///   undervoltage+ = V < V_uv  or (undervoltage and V < V_rel)          (hysteresis)
///   trip: max_k |i_k| > I_trip (I_trip > 0) latches the inverter off until t + T_reset
/// Returns true while the inverter is enabled (neither locked out nor tripped).
inline bool DriveProtectionStep(const DriveParams& p, double t, double vbus,
                                const double i_meas[3], DriveProtectionState* s) {
  s->undervoltage = vbus < p.undervoltage_trip ||
                    (s->undervoltage && vbus < p.undervoltage_release);
  if (p.trip_current > 0.0 &&
      std::max({std::fabs(i_meas[0]), std::fabs(i_meas[1]), std::fabs(i_meas[2])}) >
          p.trip_current) {
    s->trip_until = t + p.trip_reset_time;
  }
  s->tripped = t < s->trip_until;
  return !s->undervoltage && !s->tripped;
}

// ---- Velocity loop (speed estimate, PI to the current command, current limit) --------------

struct VelocityLoopState {
  double xi = 0.0;          ///< PI integrator [A]
  double theta_prev = 0.0;  ///< motor angle sample at the previous instant [rad]
};

struct VelocityLoopOutput {
  double omega_meas = 0.0;  ///< speed estimate [rad/s]
  double i_cmd = 0.0;       ///< DC-equivalent current command after the limit [A]
  bool saturated = false;   ///< the limit clipped the command
};

/// One sample of the velocity loop on a speed estimate w_meas [rad/s] (VelocityLoopStep makes
/// it from the encoder angle; Hall commutation from the sector edges, HallSpeedStep), with
/// DriveParams kp = speed_kp, ki = speed_ki, I = current_limit:
///   speed mode:   e = w* - w_meas,  u = kp e + xi,  I* = clamp(u, -I, I);
///                 xi+ = clamp(xi + T ki e, -I, I), the increment skipped while saturated
///                 unless e drives u back inside (conditional integration)
///   current mode: I* = clamp(i_demand, -I, I)  (the drive only limits the demand)
inline VelocityLoopOutput VelocityLoopFromSpeed(const DriveParams& p, double period,
                                                double omega_meas, bool current_mode,
                                                double omega_cmd, double i_demand,
                                                VelocityLoopState* s) {
  VelocityLoopOutput out;
  out.omega_meas = omega_meas;
  const double limit = p.current_limit;
  if (current_mode) {
    out.i_cmd = std::clamp(i_demand, -limit, limit);
    out.saturated = out.i_cmd != i_demand;
    return out;
  }
  const double err = omega_cmd - out.omega_meas;
  const double u = p.speed_kp * err + s->xi;
  out.i_cmd = std::clamp(u, -limit, limit);
  out.saturated = out.i_cmd != u;
  if (!out.saturated || (u > limit ? err < 0.0 : err > 0.0)) {
    s->xi += period * p.speed_ki * err;
  }
  s->xi = std::clamp(s->xi, -limit, limit);
  return out;
}

/// VelocityLoopFromSpeed with the encoder estimate w_meas = (th_meas - th_prev) / T,
/// th_prev+ = th_meas.
inline VelocityLoopOutput VelocityLoopStep(const DriveParams& p, double period,
                                           double theta_meas, bool current_mode,
                                           double omega_cmd, double i_demand,
                                           VelocityLoopState* s) {
  const double omega_meas = (theta_meas - s->theta_prev) / period;
  s->theta_prev = theta_meas;
  return VelocityLoopFromSpeed(p, period, omega_meas, current_mode, omega_cmd, i_demand, s);
}

// ---- Master: position loop of the test EMA, force loop of the load EMA ---------------------

/// The master's position loop (no state), MasterParams kp = position_kp, v_max = max_velocity:
///   position mode: v* = clamp(kp (x* - x_meas) + dx*/dt, -v_max, v_max)
///   velocity mode: v* = clamp(x*, -v_max, v_max)      (the command is a ram velocity)
///   torque mode:   v* = 0
///   w* = clamp(v* / r, -w_max, w_max)   (r [m/rad] the transmission, w_max = max_speed)
/// Returns w*, the speed command to the test EMA's velocity loop [rad/s].
inline double PositionLoopStep(const MasterParams& m, ControlMode mode, double r,
                               double omega_max, double command, double command_rate,
                               double x_meas) {
  double v_cmd = 0.0;
  switch (mode) {
    case ControlMode::kPosition:
      v_cmd = m.position_kp * (command - x_meas) + command_rate;
      break;
    case ControlMode::kVelocity:
      v_cmd = command;
      break;
    case ControlMode::kTorque:
      v_cmd = 0.0;
      break;
  }
  v_cmd = std::clamp(v_cmd, -m.max_velocity, m.max_velocity);
  return std::clamp(v_cmd / r, -omega_max, omega_max);
}

struct RejoinState {
  double gap = 0.0;       ///< g = x_ref - x* [m]
  double gap_rate = 0.0;  ///< dg/dt [m/s]
  bool active = false;
};

struct RejoinOutput {
  double reference = 0.0;  ///< x_ref [m]
  double rate = 0.0;       ///< dx_ref/dt [m/s]
  double acceleration = 0.0;  ///< d2x_ref/dt2 [m/s^2]
};

/// Bumpless re-join of the position reference after an outage, from the command x* (rate and
/// acceleration) and the measured ram position and velocity (the drive's speed estimate times
/// r); MasterParams tau = rejoin_time, w = 1 / tau:
///   no authority:  g = x_meas - x*, dg/dt = v_meas - dx*/dt (the reference moves with the ram)
///   restored:      d2g/dt2 = -2 w dg/dt - w^2 g   (critically damped: no step in the
///                  reference's rate or position, back on the command within a few tau),
///                  semi-implicit Euler per sample; inactive again once |g| < 1e-7 m and
///                  |dg/dt| < 1e-6 m/s
///   x_ref = x* + g,  dx_ref/dt = dx*/dt + dg/dt,  d2x_ref/dt2 = d2x*/dt2 + d2g/dt2.
inline RejoinOutput RejoinStep(const MasterParams& m, double period, bool authority,
                               double command, double command_rate, double command_acc,
                               double x_meas, double v_meas, RejoinState* s) {
  RejoinOutput out{command, command_rate, command_acc};
  if (!authority) {
    s->gap = x_meas - command;
    s->gap_rate = v_meas - command_rate;
    s->active = true;
    out.reference = x_meas;
    out.rate = v_meas;
    out.acceleration = 0.0;
    return out;
  }
  if (!s->active) return out;
  const double w = 1.0 / m.rejoin_time;
  const double acc = -2.0 * w * s->gap_rate - w * w * s->gap;
  s->gap_rate += period * acc;
  s->gap += period * s->gap_rate;
  s->active = std::fabs(s->gap) >= 1e-7 || std::fabs(s->gap_rate) >= 1e-6;
  if (!s->active) {
    s->gap = s->gap_rate = 0.0;
    return out;
  }
  out.reference = command + s->gap;
  out.rate = command_rate + s->gap_rate;
  out.acceleration = command_acc + acc;
  return out;
}

struct ForceLoopState {
  double xi = 0.0;  ///< integrator [A]
};

struct ForceLoopOutput {
  double i_demand = 0.0;  ///< current demand to the load drive (torque mode) [A]
  double omega_ff = 0.0;  ///< feed-forward speed, also the load drive's speed command [rad/s]
};

/// The master's force loop on the load EMA (MasterParams kp_F, ki_F, k_d, w = force_feedforward),
/// from the commanded force F*, the load-cell sample F_meas and the test ram's commanded
/// velocity and acceleration (the load ram follows it mirrored: v_ff = -v_test, a_ff = -a_test):
///   w_ff = v_ff / r,  eta = 1/eta_f if w_ff >= 0 else eta_b     (driving / back-driven)
///   tau_ff = r F* eta + (J + m r^2) a_ff / r + tau_c s(w_ff / w_s)
///   e = F* - F_meas,  xi+ = clamp(xi + T ki_F e, -I, I)
///   I_demand = w tau_ff / kt + kp_F e + xi+ + k_d (w_ff - w_meas)
/// with the load EMA's J, m, tau_c, w_s, I = current_limit, kt and transmission (r, eta_f, eta_b).
inline ForceLoopOutput ForceLoopStep(const MasterParams& m, const EmaParams& load,
                                     const Transmission& tr, double kt, double period,
                                     double force_cmd, double force_meas, double v_ff,
                                     double a_ff, double omega_meas, ForceLoopState* s) {
  ForceLoopOutput out;
  const double r = tr.r;
  out.omega_ff = v_ff / r;
  const double eff = out.omega_ff >= 0.0 ? 1.0 / tr.eta_f : tr.eta_b;
  const double tau_ff = r * force_cmd * eff +
                        (load.motor.inertia + load.ram.mass * r * r) * a_ff / r +
                        load.bearing.coulomb * SmoothSign(out.omega_ff / load.bearing.smoothing_speed);
  const double err = force_cmd - force_meas;
  const double lim = load.drive.current_limit;
  s->xi = std::clamp(s->xi + period * m.force_ki * err, -lim, lim);
  out.i_demand = m.force_feedforward * tau_ff / kt + m.force_kp * err + s->xi +
                 m.force_damping * (out.omega_ff - omega_meas);
  return out;
}

// ---- Hall sensors: six-step sectors and the speed from their edges --------------------------

/// The electrical angle the drive commutates on in Hall sector s (three Hall sensors 120 deg
/// apart, aligned with the six-step sectors of SixStepSector): the sector's centre,
/// th_s = pi/3 (s + 1), where the six-step commutation g equals that of every angle in the sector.
inline double HallSectorCentre(int sector) { return units::kPi / 3.0 * (sector + 1); }

struct HallSpeedState {
  int sector = -1;        ///< last sector seen (-1: none yet)
  double t_edge = 0.0;    ///< [s] time of the last edge
  double omega = 0.0;     ///< [rad/s] speed estimate
  bool timed = false;     ///< t_edge is a real edge (the first sector seen is not)
};

/// One sample of the Hall speed estimate at time t in sector s, p pole pairs, with t_c the
/// edge's time from the drive's capture timer (t_c <= t; t_c = t without one):
///   edge to the next sector (s = s_prev +- 1 mod 6), after a timed edge:
///       w = +-(pi/3) / (p (t_c - t_edge)),  t_edge = t_c     (60 electrical degrees per edge)
///   any other edge (a skipped or wrong sector): w = 0, t_edge = t_c
///   no edge: |w| <= (pi/3) / (p (t - t_edge))  (the next edge is already that late)
/// Returns w [rad/s, mechanical].
inline double HallSpeedStep(double pole_pairs, double t, double t_capture, int sector,
                            HallSpeedState* s) {
  constexpr double kEdge = units::kPi / 3.0;
  if (s->sector < 0) {
    s->sector = sector;
    s->t_edge = t_capture;
    return s->omega = 0.0;
  }
  if (sector != s->sector) {
    const int up = (s->sector + 1) % 6, down = (s->sector + 5) % 6;
    const double dt = t_capture - s->t_edge;
    if ((sector == up || sector == down) && s->timed && dt > 0.0) {
      s->omega = (sector == up ? kEdge : -kEdge) / (pole_pairs * dt);
    } else {
      s->omega = 0.0;
    }
    s->timed = sector == up || sector == down;
    s->sector = sector;
    s->t_edge = t_capture;
    return s->omega;
  }
  const double dt = t - s->t_edge;
  if (dt > 0.0) {
    const double bound = kEdge / (pole_pairs * dt);
    s->omega = std::clamp(s->omega, -bound, bound);
  }
  return s->omega;
}
inline double HallSpeedStep(double pole_pairs, double t, int sector, HallSpeedState* s) {
  return HallSpeedStep(pole_pairs, t, t, sector, s);
}

/// The electrical angle the drive estimates between Hall edges at time t: from the boundary the
/// last edge crossed, th = th_b + p w (t - t_edge), kept inside the current sector
/// [pi/6 + s pi/3, pi/6 + (s + 1) pi/3] (1e-6 rad in from its ends, so the commutation stays the
/// sector's); the sector centre HallSectorCentre(s) before the first timed edge or at w = 0.
inline double HallAngle(const HallSpeedState& s, double pole_pairs, double t) {
  const int sector = s.sector < 0 ? 0 : s.sector;
  if (!s.timed || s.omega == 0.0) return HallSectorCentre(sector);
  constexpr double kSector = units::kPi / 3.0;
  const double start = units::kPi / 6.0 + sector * kSector;
  const double entry = s.omega > 0.0 ? start : start + kSector;
  return std::clamp(entry + pole_pairs * s.omega * (t - s.t_edge), start + 1e-6,
                    start + kSector - 1e-6);
}

// ---- Motor-alone open loop: six-step commutation --------------------------------------------

/// Six-step sectors: in sector s phase kSixStepHigh[s] is at +V/2, kSixStepLow[s] at -V/2, the
/// third open.
inline constexpr int kSixStepHigh[6] = {0, 0, 1, 1, 2, 2};
inline constexpr int kSixStepLow[6] = {1, 2, 2, 0, 0, 1};

/// The sector of electrical angle th: s covers th in [pi/6 + s pi/3, pi/6 + (s+1) pi/3), mod 2 pi.
inline int SixStepSector(double theta_e) {
  const double w = WrapAngle(theta_e - units::kPi / 6.0);
  return std::clamp(static_cast<int>(w / (units::kPi / 3.0)), 0, 5);
}

}  // namespace emaphm::ema
