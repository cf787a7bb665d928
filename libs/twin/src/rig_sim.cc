#include "emaphm/twin/rig_sim.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "emaphm/core/random.h"
#include "emaphm/core/units.h"
#include "emaphm/core/waveforms.h"
#include "emaphm/twin/nut.h"

namespace emaphm::twin {
namespace {

constexpr double kTwoPi = 2.0 * units::kPi;
constexpr double kAmplitudeTimeConstant = 2.0e-2;  // [s] drive's supply-limit loop

struct MotionState {
  double theta = 0.0, omega = 0.0, theta_cmd = 0.0;
  double ia = 0.0, ib = 0.0;                        // kFull
  double amplitude = 0.0;                           // I [A]
  double integral = 0.0, u = 0.0, step_rate = 0.0;  // [m/s]
  NutState nut;
  double x_filtered = 0.0, i_filtered = 0.0;
  double electromagnetic_power = 0.0;  // T_e omega without detent, low-passed [W]
  double torque_demand = 0.0;          // r F_ax + b_r omega, low-passed [N*m]
};

double FrictionForce(const FrictionParams& f, const ProfileParams& pr, double load, double x,
                     double v) {
  const double s = SmoothSign(v / f.smoothing_speed);
  const double w = 0.5 * (1.0 + s);
  const double xi = std::clamp(2.0 * (x - pr.low) / (pr.high - pr.low) - 1.0, -1.0, 1.0);
  const double coulomb = f.coulomb_extend * w + f.coulomb_retract * (1.0 - w) +
                         f.stroke_slope * xi + f.stroke_curvature * 0.5 * (3.0 * xi * xi - 1.0) +
                         f.load_coefficient * std::fabs(load);
  return coulomb * s + f.viscous * v;
}

double SpallTorque(const ScrewParams& s, double x, double theta, double omega,
                   double smoothing_omega, double axial_force) {
  if (s.spalls.empty()) return 0.0;
  const double balls_per_turn = std::numbers::pi * s.pitch_diameter / s.ball_diameter;
  double torque = 0.0;
  for (const auto& sp : s.spalls) {
    if (std::fabs(x - sp.position) >= 0.5 * s.nut_length) continue;
    const double sign = SmoothSign(omega / smoothing_omega);
    torque += (sp.drag_torque + sp.drag_per_newton * std::fabs(axial_force)) *
                  (sign + sp.ripple * std::sin(0.5 * balls_per_turn * theta)) -
              sp.preload_relief * sign;
  }
  return torque;
}

// The amplitude the supply-current limit allows, never below the one that gives the torque
// demand at a load angle of 60 electrical degrees (the drive keeps the motor in step).
double AmplitudeTarget(const RigParams& p, double electromagnetic_power, double torque_demand) {
  const double run = p.drive.run_current;
  const double limit = p.drive.supply_current_limit;
  if (limit <= 0.0) return run;
  const double copper =
      p.drive.efficiency * (limit * p.drive.bus_voltage - p.drive.quiescent_power) -
      electromagnetic_power;
  const double amplitude = std::sqrt(std::max(copper, 0.0) / p.motor.resistance);
  const double floor =
      std::fabs(torque_demand) / (p.motor.torque_constant * std::sin(units::kPi / 3.0));
  return std::clamp(amplitude, std::min(floor, run), run);
}

}  // namespace

double SetPoint(const ProfileParams& pr, double t) {
  const double tau = t + pr.lead_in;
  const double speed = (pr.high - pr.low) / pr.move_time;
  if (tau <= 0.0) return pr.low;
  if (tau < pr.move_time) return pr.low + speed * tau;
  if (tau < pr.move_time + pr.dwell) return pr.high;
  if (tau < 2.0 * pr.move_time + pr.dwell) return pr.high - speed * (tau - pr.move_time - pr.dwell);
  return pr.low;
}

SimulatedCycle SimulateRigCycle(const RigParams& p, const CycleRequest& req) {
  const auto& m = p.motor;
  const double r = p.screw.lead / kTwoPi;
  const double inertia = m.rotor_inertia + p.screw.inertia;
  const double h = p.step;
  const double t0 = -(p.profile.settle + p.profile.lead_in);
  const int n_ctrl = std::max(1, static_cast<int>(std::lround(p.controller.period / h)));
  const int n_sample = std::max(1, static_cast<int>(std::lround(p.sensors.sample_period / h)));
  const long first_sample = std::lround(-t0 / h);
  const long n_steps = first_sample + static_cast<long>(p.sensors.samples - 1) * n_sample;
  const double omega_s = p.friction.smoothing_speed / r;
  const NutContact contact = MakeNutContact(p.load_train, p.screw.stiffness, p.screw.backlash);

  RandomStream pos_noise(req.seed, "twin.sensor.position");
  RandomStream cur_noise(req.seed, "twin.sensor.current");
  RandomStream loop_noise(req.seed, "twin.controller.position");
  const double sd_x = req.noise ? p.sensors.position_noise : 0.0;
  const double sd_i = req.noise ? p.sensors.current_noise : 0.0;

  SimulatedCycle out;
  auto& c = out.cycle;
  c.source = "twin";
  c.condition = req.condition;
  c.run = req.run;
  c.cycle = req.cycle;
  c.load = req.load;

  MotionState s;
  // At rest the nut sits at the low end on its flank (NutAtRest) and the field holds the load at
  // the static load angle: k I sin(N_r delta) = r F_ext.
  const double flank =
      p.profile.low - NutAtRest(p.screw.stiffness, p.screw.backlash, 0.0, req.load).x;
  const double hold = r * req.load / (m.torque_constant * p.drive.run_current);
  s.theta = flank / r;
  s.theta_cmd = s.theta - (std::fabs(hold) < 1.0 ? std::asin(hold) / m.rotor_teeth : 0.0);
  s.amplitude = p.drive.run_current;
  s.nut = NutAtRest(p.screw.stiffness, p.screw.backlash, flank, req.load);
  s.x_filtered = s.nut.x;
  s.i_filtered = ema::StepperSupplyCurrent(p.drive, m.resistance * s.amplitude * s.amplitude);
  const double a_x = p.sensors.position_tau > 0 ? std::min(1.0, h / p.sensors.position_tau) : 1.0;
  const double a_i = p.sensors.current_tau > 0 ? std::min(1.0, h / p.sensors.current_tau) : 1.0;

  for (long k = 0; k <= n_steps; ++k) {
    const double t = t0 + k * h;
    if (k % n_ctrl == 0) {
      const double e = SetPoint(p.profile, t) - (s.x_filtered + sd_x * loop_noise.Normal());
      const double raw =
          p.controller.kp * e + p.controller.ki * (s.integral + e * p.controller.period);
      if (std::fabs(raw) < p.controller.max_speed) s.integral += e * p.controller.period;
      s.u = std::clamp(raw, -p.controller.max_speed, p.controller.max_speed);
    }
    const double dv = p.controller.max_acceleration * h;
    s.step_rate += std::clamp(s.u - s.step_rate, -dv, dv);
    s.theta_cmd += h * s.step_rate / r;
    const double target = AmplitudeTarget(p, s.electromagnetic_power, s.torque_demand);
    const double amplitude_rate = (target - s.amplitude) / kAmplitudeTimeConstant;
    s.amplitude += h * amplitude_rate;
    const ema::PhasePair ref = ema::MicrostepCurrents(m, s.amplitude, s.theta_cmd);
    double terminal_power = 0.0;
    ema::PhasePair i = ref;
    if (p.electrical == Electrical::kFull) {
      const ema::PhasePair cur{s.ia, s.ib};
      const ema::PhasePair emf = ema::StepperBackEmf(m, s.theta, s.omega);
      const ema::PhasePair v = ema::StepperDriveVoltages(m, p.drive, ref, cur, emf);
      const ema::PhasePair di = ema::StepperCurrentRates(m, v, cur, emf);
      // v . i at the step's mid-point current: with i_n alone the explicit step would lose
      // (L / 2h) |i_{n+1} - i_n|^2 of the stored-energy change (2 W at 240 Hz, 20 us).
      terminal_power = v.a * (cur.a + 0.5 * h * di.a) + v.b * (cur.b + 0.5 * h * di.b);
      s.ia += h * di.a;
      s.ib += h * di.b;
      i = cur;
    }
    const double torque = ema::StepperTorque(m, i, s.theta);
    const double detent = -m.detent_torque * std::sin(4.0 * m.rotor_teeth * s.theta);
    const double em_power = (torque - detent) * s.omega;
    if (p.electrical == Electrical::kIdealCurrent) {
      terminal_power = ema::StepperIdealTerminalPower(m, s.amplitude, amplitude_rate, em_power);
    }
    const double supply = ema::StepperSupplyCurrent(p.drive, terminal_power);
    const NutInputs nut_in{.screw = r * s.theta, .screw_velocity = r * s.omega,
                           .external_load = req.load, .seal_drag = p.friction.seal_drag,
                           .smoothing_speed = p.friction.smoothing_speed};
    const double x_nut = s.nut.x;
    const auto friction = [&](double v) {
      return FrictionForce(p.friction, p.profile, req.load, x_nut, v);
    };
    const double f_ax = StepNut(p.load_train, contact, nut_in, friction, h, &s.nut).screw_load;
    const double a_lim = h / kAmplitudeTimeConstant;
    s.electromagnetic_power += a_lim * (em_power - s.electromagnetic_power);
    s.torque_demand += a_lim * (r * f_ax + p.friction.rotor_damping * s.omega - s.torque_demand);
    const double t_spall = SpallTorque(p.screw, s.nut.x, s.theta, s.omega, omega_s, f_ax);
    s.omega += h * (torque - p.friction.rotor_damping * s.omega - r * f_ax - t_spall) / inertia;
    s.theta += h * s.omega;
    s.x_filtered += a_x * (s.nut.x - s.x_filtered);
    s.i_filtered += a_i * (supply - s.i_filtered);

    const double load_angle = std::fabs(m.rotor_teeth * (s.theta - s.theta_cmd));
    if (k >= first_sample) {
      out.max_load_angle = std::max(out.max_load_angle, load_angle);
      out.max_supply_current = std::max(out.max_supply_current, supply);
      if (load_angle > std::numbers::pi) out.pulled_out = true;
      if ((k - first_sample) % n_sample == 0) {
        const double sp = SetPoint(p.profile, t);
        const double pos = s.x_filtered + sd_x * pos_noise.Normal();
        c.time.push_back(static_cast<double>(c.time.size()) * p.sensors.sample_period);
        c.set_point.push_back(sp);
        c.position.push_back(pos);
        c.current.push_back(s.i_filtered + p.sensors.current_offset + sd_i * cur_noise.Normal());
        out.position_error.push_back(sp - pos);
      }
    }
  }
  return out;
}

}  // namespace emaphm::twin
