#include "emaphm/diagnosis/synthetic_plant.h"

#include <algorithm>
#include <cmath>

#include "emaphm/core/random.h"
#include "emaphm/core/units.h"

namespace emaphm::diagnosis {

TimeSeries GenerateSyntheticRun(const SyntheticPlantOptions& o) {
  const ReducedModelParams& m = o.model;
  const double pi = units::kPi;
  const auto n = static_cast<std::size_t>(std::llround(o.duration * o.sample_rate)) + 1;
  TimeSeries ts;
  auto& t = ts.time();
  t.resize(n);
  std::vector<double> x_meas(n), theta_q(n), ia(n), ib(n), ic(n), vbus(n), ibus(n), temp(n),
      force(n), icmd(n), lim(n), speed(n), x_true(n), turns(n), fric(n), bias(n);
  RandomStream r_i(o.seed, "synthetic.current"), r_v(o.seed, "synthetic.voltage"),
      r_f(o.seed, "synthetic.force"), r_x(o.seed, "synthetic.position"),
      r_t(o.seed, "synthetic.temperature");
  const double s = m.Scale();
  const double w0 = 2.0 * pi * o.frequency;
  const double quantum = 2.0 * pi / o.encoder_counts;
  for (std::size_t k = 0; k < n; ++k) {
    const double tk = static_cast<double>(k) / o.sample_rate;
    t[k] = tk;
    double x = o.x_mid + o.amplitude * std::sin(w0 * tk);
    double v = o.amplitude * w0 * std::cos(w0 * tk);
    double a = -o.amplitude * w0 * w0 * std::sin(w0 * tk);
    if (o.dwell > 0.0) {
      // Half cycles of 1 / (2 f): a cosine move between the ends over (1 - dwell) of each, then
      // at rest at the end reached (from x_mid - A at t = 0).
      const double half = 0.5 / o.frequency, move = half * (1.0 - o.dwell);
      const double in_cycle = std::fmod(tk, 2.0 * half);
      const double dir = in_cycle < half ? 1.0 : -1.0;
      const double tau = in_cycle < half ? in_cycle : in_cycle - half;
      const double rate = pi / move;
      if (tau < move) {
        x = o.x_mid - dir * o.amplitude * std::cos(rate * tau);
        v = dir * o.amplitude * rate * std::sin(rate * tau);
        a = dir * o.amplitude * rate * rate * std::cos(rate * tau);
      } else {
        x = o.x_mid + dir * o.amplitude;
        v = a = 0.0;
      }
    }
    const double square = std::sin(2.0 * pi * o.load_frequency * tk) >= 0.0 ? 1.0 : -1.0;
    const double f_true = o.load_mean + o.load_step * square;
    // Lost motion: the nut rests on the flank the load pushes it against, b/2 behind the screw.
    const double play = 0.5 * o.backlash(tk) * (f_true >= 0.0 ? 1.0 : -1.0);
    const double theta = (x - m.position_offset + m.compliance * f_true + play) / s;
    const double w = v / s, dw = a / s;
    const double kappa = o.kappa(tk);
    const double fr = o.friction_fraction(tk);
    const double coulomb = m.coulomb + fr * m.TorqueCapacity();
    const double tau = coulomb * SmoothSign(w / m.friction_smoothing_speed) + m.viscous * w +
                       m.inertia * dw + ReflectedLoadTorque(m, f_true, w);
    double i = tau / (kappa * m.torque_constant);
    bool limited = false;
    if (std::abs(i) > m.current_limit) {
      i = std::copysign(m.current_limit, i);
      limited = true;
    }
    const double temperature = o.temperature_start + o.temperature_rate * tk;
    // 120-degree block (six-step) commutation: phase k carries +i / -i where its back-EMF is
    // on the +1 / -1 flat top, zero on the slopes.
    double ph[3];
    CommutationValues(BackEmfShape::kTrapezoidal, o.pole_pairs * theta, ph);
    for (double& p : ph) p *= i;
    const double sum_i2 = 2.0 * i * i;
    // The torque actually produced when limited is less than required; the motion stays as
    // prescribed here, so the torque balance does not hold on these samples (as in a real run
    // where the estimate must exclude them).
    const double power = kappa * (m.Resistance(temperature) * sum_i2 + m.torque_constant * i * w) +
                         m.bus_power_offset;
    const double vb = o.bus_voltage + o.voltage_noise * r_v.Normal();
    ia[k] = ph[0] + o.current_noise * r_i.Normal();
    ib[k] = ph[1] + o.current_noise * r_i.Normal();
    ic[k] = ph[2] + o.current_noise * r_i.Normal();
    vbus[k] = vb;
    ibus[k] = power / o.bus_voltage + o.current_noise * r_i.Normal();
    temp[k] = temperature + o.temperature_noise * r_t.Normal();
    force[k] = f_true + o.force_noise * r_f.Normal();
    icmd[k] = i;
    lim[k] = limited ? 1.0 : 0.0;
    speed[k] = w;
    x_true[k] = x;
    theta_q[k] = quantum * std::floor(theta / quantum);
    x_meas[k] = o.sensor_gain(tk) * x + o.sensor_bias(tk) + o.position_noise * r_x.Normal();
    turns[k] = 3.0 * kappa - 2.0;
    fric[k] = fr;
    bias[k] = o.sensor_bias(tk);
  }
  ts.Add("test.sensor.ram_position", "m", "LVDT", std::move(x_meas));
  ts.Add("test.sensor.motor_angle", "rad", "encoder", std::move(theta_q));
  ts.Add("test.sensor.phase_a_current", "A", "", std::move(ia));
  ts.Add("test.sensor.phase_b_current", "A", "", std::move(ib));
  ts.Add("test.sensor.phase_c_current", "A", "", std::move(ic));
  ts.Add("test.sensor.bus_voltage", "V", "", std::move(vbus));
  ts.Add("test.sensor.bus_current", "A", "", std::move(ibus));
  ts.Add("test.sensor.winding_temperature", "K", "", std::move(temp));
  ts.Add("bed.sensor.load_cell", "N", "", std::move(force));
  ts.Add("test.drive.current_command", "A", "", std::move(icmd));
  ts.Add("test.drive.current_limited", "1", "", std::move(lim));
  ts.Add("test.motor.speed", "rad/s", "truth", std::move(speed));
  ts.Add("test.ram.position", "m", "truth", std::move(x_true));
  ts.Add("fault.test.motor.phase_a.turns_fraction.gain", "1", "truth", std::move(turns));
  ts.Add("fault.test.bearing.friction.offset", "1", "truth", std::move(fric));
  ts.Add("fault.test.sensor.ram_position.bias", "m", "truth", std::move(bias));
  ts.metadata()["generator"] = "emaphm::diagnosis::GenerateSyntheticRun";
  return ts;
}

}  // namespace emaphm::diagnosis
