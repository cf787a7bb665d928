// The test bed's continuous dynamics: the fused derivative of every block of both actuators,
// full fidelity (per-phase electrics, compliant drivetrain), reduced fidelity (DC-equivalent
// electrics, rigid drivetrain) and the motor-alone test. The equations are in docs/model.md
// and, block by block, in blocks.h.
#include <cmath>

#include "emaphm/ema/test_bed.h"
#include "test_bed_internal.h"

namespace emaphm::ema {

using internal::DcCurrent;
using internal::EmaOf;
using internal::LoadCellForceOf;
using internal::ThermalFactor;

namespace {

// The DC link (SupplyParams): C dV/dt = i_s - i_inv - V / R_bleed - [chopper] V / R_ch with the
// diode-blocked source i_s = a max(0, V_s - V) / R_s, and the supply's energy audit.
inline void SupplyDerivatives(const EmaParams& p, const EmaDerived& d, const EmaDiscrete& dd,
                              double vbus, double i_inv, double* xd) {
  const double v_s = p.drive.bus_voltage;
  const double i_s = vbus < v_s ? (v_s - vbus) * d.inv_r_source : 0.0;
  const double g_ch = dd.chopper_on ? d.inv_r_chopper : 0.0;
  const double i_bleed = vbus * d.inv_r_bleed;
  const double i_ch = vbus * g_ch;
  xd[kVbus] = (i_s - i_inv - i_bleed - i_ch) * d.inv_capacitance;
  xd[kESource] = v_s * i_s;
  xd[kESupplyLoss] = (v_s - vbus) * i_s + vbus * i_bleed;
  xd[kEChopper] = vbus * i_ch;
}

// A jam (a seized ball return) is friction at the screw-nut contact: a torque r F_jam on the
// screw against its rotation relative to the nut, whose sliding speed is r omega. It acts on
// the motor side, like the bearing: on the ram's 8 kg the regularised Coulomb slope F_jam / v_s
// (2e7 N s/m at 20 kN) made the explicit step unstable, the ram chattered and a jam beyond the
// drive's torque did not stall it (docs/model.md "Jam"). Reflected to the motor the slope is
// r^2 F_jam / v_s, stable for F_jam h r^2 / (v_s J) < 2.5 (about 90 kN at h = 0.1 ms).
inline double JamTorque(const ScrewParams& s, const EmaDerived& d, double omega) {
  if (s.jam_force == 0.0) return 0.0;
  const double r = d.tr.r;
  return r * s.jam_force * SmoothSign(r * omega * d.inv_smoothing_velocity);
}

}  // namespace

inline void TestBed::EmaDerivatives(int e, const BedContext& c, double /*t*/, const double* x,
                                    double f_ext, double* xdot) const {
  // Full fidelity: per-phase R-L electrics and the compliant drivetrain.
  const EmaParams& p = EmaOf(c.params, e);
  const EmaConfig& cfg = EmaOf(config_, e);
  const EmaDerived& d = c.derived[e];
  const EmaDiscrete& dd = c.ema[e];
  const double* xe = x + e * kEmaStates;
  double* xd = xdot + e * kEmaStates;
  const double omega = xe[kOmega];
  const double v = xe[kV];
  const double thermal = ThermalFactor(p.motor, xe[kTw]);
  double f[3];
  BackEmfShapes(cfg.back_emf, d.pole_pairs * xe[kTheta], f);
  // The averaged inverter holds its modulation between samples: v_k = m_k V(t).
  const double vbus = xe[kVbus];
  double vk[3] = {dd.m[0] * vbus, dd.m[1] * vbus, dd.m[2] * vbus};
  const double limit = p.drive.phase_current_limit;
  if (std::fabs(xe[kIa]) >= limit || std::fabs(xe[kIb]) >= limit || std::fabs(xe[kIc]) >= limit)
      [[unlikely]] {
    (void)ClampPhaseVoltages(d.phase, thermal, xe + kIa, omega, f, limit, 0.5 * vbus, vk);
  }
  MotorElectricalOutput me;
  MotorElectrical(d.phase, thermal, vk, xe + kIa, omega, f, &me);
  xd[kIa] = me.di[0];
  xd[kIb] = me.di[1];
  xd[kIc] = me.di[2];
  const double tau_bearing = BearingTorque(d.bearing, omega);
  const double tau_rotor = p.motor.damping * omega;
  const double f_stop = EndStopForce(p.ram, xe[kX], v);
  const double tau_jam = JamTorque(p.screw, d, omega);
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
  xd[kOmega] = (me.torque - tau_bearing - tau_rotor - tau_trans - tau_jam) * d.inv_inertia;
  xd[kV] = (f_screw - f_ext - f_stop) * d.inv_mass;
  xd[kX] = v;
  xd[kTheta] = omega;
  ThermalDerivatives(d.thermal, me.p_copper, xe[kTw], xe[kTs], c.params.ambient_temperature,
                     xd + kTw, xd + kTs);
  xd[kEElec] = me.p_input;
  xd[kECopper] = me.p_copper;
  xd[kEFriction] = (tau_bearing + tau_rotor) * omega + p_trans_loss + tau_jam * omega +
                       p_stop_loss;
  xd[kEOutput] = f_ext * v;
  SupplyDerivatives(p, d, dd, vbus, vbus > 1e-6 ? me.p_input / vbus : 0.0, xd);
}

[[gnu::always_inline]] inline void TestBed::ReducedEmaDerivatives(int e, const BedContext& c,
                                                                   const double* x, double f_ext,
                                                                   double* xdot) const {
  // Reduced fidelity: the DC equivalent of the electrics (torque = ke_path I, copper loss =
  // R_path I^2, sector averages) and a rigid drivetrain, x = x0 + r theta, v = r omega. The nut
  // force is the quasi-static load F_q (ram force, end stop, jam) plus the ram's inertia:
  //   J w' = tau - tau_f - r k (F_q + m r w'),  k the transmission's efficiency factor.
  const EmaParams& p = EmaOf(c.params, e);
  const EmaConfig& cfg = EmaOf(config_, e);
  const EmaDerived& d = c.derived[e];
  const EmaDiscrete& dd = c.ema[e];
  const double* xe = x + e * kEmaStates;
  double* xd = xdot + e * kEmaStates;
  const double omega = xe[kOmega];
  const double v = xe[kV];
  const double pos = xe[kX];
  const double thermal = ThermalFactor(p.motor, xe[kTw]);
  const double dc = DcCurrent(d, p, cfg.back_emf == BackEmfShape::kSinusoidal, xe[kVbus],
                              dd.v[0], dd.i_cmd, thermal, omega);
  const double torque = d.ke_path * dc;
  const double p_copper = d.r_path * thermal * dc * dc;
  const double tau_loss =
      BearingTorque(d.bearing, omega) + p.motor.damping * omega + JamTorque(p.screw, d, omega);
  double f_q = f_ext, p_extra_loss = 0.0;
  if (pos > p.ram.stroke_max || pos < p.ram.stroke_min) [[unlikely]] {
    const double f_stop = EndStopForce(p.ram, pos, v);
    const double pen = pos > p.ram.stroke_max ? pos - p.ram.stroke_max : pos - p.ram.stroke_min;
    f_q += f_stop;
    p_extra_loss += (f_stop - p.ram.end_stop_stiffness * pen) * v;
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
  // The DC link steps at the control instants (ReducedSupplyStep): its time constant R_s C is
  // far below the 2 ms step.
  xd[kVbus] = xd[kESource] = xd[kESupplyLoss] = xd[kEChopper] = 0.0;
}

void TestBed::MotorAloneDerivatives(const BedContext& c, double t, const double* x,
                                    double* xd) const {
  const EmaParams& p = c.params.test;
  const EmaConfig& cfg = config_.test;
  const EmaDerived& d = c.derived[0];
  const EmaDiscrete& dd = c.ema[0];
  const double omega = x[kOmega];
  const double thermal = ThermalFactor(p.motor, x[kTw]);
  PhaseConstants pc = d.phase;
  for (int k = 0; k < 3; ++k) pc.r[k] *= thermal;
  double f[3];
  BackEmfShapes(cfg.back_emf, d.pole_pairs * x[kTheta], f);
  double torque = 0.0, p_copper = 0.0, p_input = 0.0;
  if (config_.motor_test_mode == MotorTestMode::kDuty && dd.sector >= 0) {
    // Six-step: phase j at +V/2, phase k at -V/2, the third open (its current held at zero).
    const int j = kSixStepHigh[dd.sector], k = kSixStepLow[dd.sector];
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
  // The motor-alone test runs from an ideal bus (drive.bus_voltage): no supply dynamics.
  xd[kVbus] = xd[kESource] = xd[kESupplyLoss] = xd[kEChopper] = 0.0;
}

void TestBed::DoCalcDerivatives(const sim::Context& context, double t, const double* x,
                                double* xdot) const {
  const auto& c = static_cast<const BedContext&>(context);
  const bool reduced = config_.fidelity == Fidelity::kReduced;
  switch (config_.configuration) {
    case BedConfiguration::kTestBed: {
      const double f_lc = LoadCellForceOf(c, x);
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

}  // namespace emaphm::ema
