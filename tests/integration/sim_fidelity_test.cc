// Simulator fidelity (issue 11) on the bundled scenarios and small purpose-built runs: the
// drive's per-phase current clamp, the DC supply and a power loss on it, restore without
// windup, voltage-command faults with one meaning in both fidelities, and the energy audit
// through the supply and through changes of the winding inductance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "emaphm/core/units.h"
#include "emaphm/ema/parameters.h"
#include "emaphm/ema/run.h"
#include "emaphm/ema/scenario.h"
#include "sanitizers.h"

namespace emaphm::ema {
namespace {

std::string ScenarioPath(const std::string& name) {
  return std::string(EMAPHM_SOURCE_DIR) + "/examples/scenarios/" + name + ".yaml";
}

std::string ScenarioText(const std::string& name) {
  std::ifstream in(ScenarioPath(name));
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

RunResult Run(const Scenario& s) {
  RunResult r = RunScenario(s);
  EXPECT_TRUE(r.summary.sim.ok()) << r.summary.sim.message;
  return r;
}

RunResult RunNamed(const std::string& name, const std::vector<std::string>& sets = {}) {
  return Run(LoadScenarioFile(ScenarioPath(name), sets));
}

RunResult RunYaml(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  return Run(LoadScenarioString(yaml, "fidelity.yaml", sets));
}

double MaxAbs(const TimeSeries& ts, const std::string& name, double t0, double t1) {
  const auto& v = ts.Get(name).values;
  double m = 0.0;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    if (ts.time()[i] >= t0 && ts.time()[i] < t1) m = std::max(m, std::fabs(v[i]));
  }
  return m;
}

double Extreme(const TimeSeries& ts, const std::string& name, double t0, double t1, bool max) {
  const auto& v = ts.Get(name).values;
  double m = max ? -1e300 : 1e300;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    if (ts.time()[i] >= t0 && ts.time()[i] < t1) m = max ? std::max(m, v[i]) : std::min(m, v[i]);
  }
  return m;
}

double Mean(const TimeSeries& ts, const std::string& name, double t0, double t1) {
  const auto& v = ts.Get(name).values;
  double s = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    if (ts.time()[i] >= t0 && ts.time()[i] < t1) {
      s += v[i];
      ++n;
    }
  }
  return n ? s / n : 0.0;
}

double RmsPhase(const TimeSeries& ts, double t0, double t1) {
  double sq = 0.0;
  int n = 0;
  for (const char* ph : {"a", "b", "c"}) {
    const auto& v = ts.Get(std::string("test.motor.phase_") + ph + "_current").values;
    for (std::size_t i = 0; i < ts.size(); ++i) {
      if (ts.time()[i] >= t0 && ts.time()[i] < t1) {
        sq += v[i] * v[i];
        ++n;
      }
    }
  }
  return n ? std::sqrt(sq / n) : 0.0;
}

double Last(const TimeSeries& ts, const std::string& name) { return ts.Get(name).values.back(); }
double First(const TimeSeries& ts, const std::string& name) { return ts.Get(name).values.front(); }

// The per-phase clamp bounds every phase current of every bundled fault scenario. The clamp acts
// at the current-loop samples (T = 100 us): a phase at I_ph = 8 A gets the opposite rail at the
// next sample, so the current can pass the clamp by what it rises in one period before that,
// dI = T (V/2 + |v_n| + |e_k|) / L_k at most; on the faulted phase of winding-short.yaml
// (L_a = 0.4^2 mH, e_a = 0.4 ke omega) the loop's own voltage is far below the rail near the
// limit and the measured overshoot is about 1 A. The bound asserted: 1.25 I_ph = 10 A. (Before
// the clamp: 17 A on winding-short.yaml at 30.4 s, 5 % of the samples over 8 A in 30-34 s.)
TEST(SimFidelity, PhaseCurrentsStayWithinTheClampOnEveryFaultScenario) {
  EMAPHM_SKIP_UNDER_SANITIZERS(
      "eight whole fault scenarios; the simulator's unit tests run its code");
  const DriveParams drive;
  const double bound = 1.25 * drive.phase_current_limit;
  for (const char* name : {"winding-short", "power-loss", "jam", "bearing-wear", "demagnetization",
                           "backlash", "position-sensor", "stuck-sensor"}) {
    const RunResult r = RunNamed(name);
    const double end = r.series.time().back() + 1.0;
    double peak = 0.0;
    for (const char* ph : {"a", "b", "c"}) {
      peak = std::max(
          peak, MaxAbs(r.series, std::string("test.motor.phase_") + ph + "_current", 0.0, end));
    }
    EXPECT_LT(peak, bound) << name;
    if (std::string(name) == "winding-short") {
      // The clamp is what acts there (the DC command limit alone let phase A reach 17 A).
      EXPECT_GT(Mean(r.series, "test.drive.phase_clamped", 26.0, 34.0), 0.0);
      EXPECT_EQ(Mean(r.series, "test.drive.phase_clamped", 1.0, 5.0), 0.0);  // healthy: never
    }
  }
}

// Power loss on the supply (power-loss.yaml, source disconnected 8-12 s): the bus-voltage
// sensor reads the DC link, which the drive discharges until its undervoltage lockout
// (200 V) and the bleed resistor then discharges further, V = V_0 exp(-t / (R_bleed C)); the
// symptom sy.bus_voltage_low of power.loss_of_motor_power shows in that channel.
TEST(SimFidelity, PowerLossDischargesTheBus) {
  for (const char* fidelity : {"full", "reduced"}) {
    std::vector<std::string> sets = {std::string("fidelity=") + fidelity};
    if (sets[0] == "fidelity=reduced") {
      sets.insert(sets.end(), {"solver.step=2e-3", "solver.method=rk3", "logging.rate=500"});
    }
    const RunResult r = RunNamed("power-loss", sets);
    const auto& ts = r.series;
    const SupplyParams sp;
    const DriveParams dp;
    // Healthy: within the source resistance's sag of 270 V.
    EXPECT_GT(Extreme(ts, "test.sensor.bus_voltage", 1.0, 8.0, false), 260.0) << fidelity;
    // Out: below the lockout within 0.5 s, the drive disabled, then the bleed decay.
    EXPECT_LT(Extreme(ts, "test.sensor.bus_voltage", 9.0, 12.0, true), dp.undervoltage_trip)
        << fidelity;
    EXPECT_EQ(Extreme(ts, "test.drive.enabled", 9.0, 12.0, true), 0.0) << fidelity;
    const double v9 = Mean(ts, "test.supply.bus_voltage", 9.0, 9.002);
    const double v11 = Mean(ts, "test.supply.bus_voltage", 11.0, 11.002);
    EXPECT_NEAR(v11, v9 * std::exp(-2.0 / (sp.bleed_resistance * sp.capacitance)), 0.01 * v11)
        << fidelity;
    // Back: the link recharges and the drive re-enables.
    EXPECT_GT(Extreme(ts, "test.sensor.bus_voltage", 12.1, 20.0, false), 260.0) << fidelity;
    EXPECT_EQ(Extreme(ts, "test.drive.enabled", 12.1, 20.0, false), 1.0) << fidelity;
    // The load EMA's supply is not affected.
    EXPECT_GT(Extreme(ts, "load.sensor.bus_voltage", 8.0, 12.0, false), 260.0) << fidelity;
  }
}

// Restore without windup: the integrators reset (locked out) or hold (output lost), and the
// position reference rejoins the command from where the ram is; the load-cell peak after the
// restore is at most 1.5x the pre-outage peak (before: 13.9 kN at 12.01 s against 2.15 kN).
TEST(SimFidelity, RestoreAfterAnOutageWithoutWindup) {
  std::string text = ScenarioText("power-loss");
  for (const char* preset : {"power-loss", "drive-output-disabled"}) {
    std::string yaml = text;
    const auto at = yaml.find("preset: power-loss");
    ASSERT_NE(at, std::string::npos);
    yaml.replace(at, std::string("preset: power-loss").size(), std::string("preset: ") + preset);
    const RunResult r = RunYaml(yaml);
    const double before = MaxAbs(r.series, "bed.load_cell.force", 0.0, 8.0);
    const double after = MaxAbs(r.series, "bed.load_cell.force", 12.0, 12.5);
    EXPECT_LT(after, 1.5 * before) << preset;
    // The ram is back on the command within 2 s of the restore.
    const auto& ts = r.series;
    double err = 0.0;
    const auto& c = ts.Get("cmd.position").values;
    const auto& x = ts.Get("test.ram.position").values;
    for (std::size_t i = 0; i < ts.size(); ++i) {
      if (ts.time()[i] >= 14.0) err = std::max(err, std::fabs(c[i] - x[i]));
    }
    EXPECT_LT(err, 0.3e-3) << preset;
  }
}

// A voltage-command fault is in volts on the inverter's phase voltages in both fidelities:
// a common-mode bias (the same on every phase) does not change the line voltages, so it
// changes nothing; a gain g scales the voltage the drive can apply to g V. (Before, reduced
// fidelity applied the fault to a unitless authority of 1: a bias of -1 V removed all of it.)
TEST(SimFidelity, VoltageCommandFaultsMeanTheSameInBothFidelities) {
  const std::string base = R"(
configuration: single-actuator
duration: 2
logging: {rate: 500}
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.02, frequency: 0.5}
  load: {type: constant, value: 3000}
)";
  for (const char* fidelity : {"full", "reduced"}) {
    const std::vector<std::string> sets = {std::string("fidelity=") + fidelity};
    const RunResult healthy = RunYaml(base, sets);
    const RunResult biased = RunYaml(base + R"(faults:
  - {target: test.drive.voltage_command, kind: bias, value: -1.0}
)",
                                     sets);
    const double i0 = RmsPhase(healthy.series, 0.5, 2.0);
    EXPECT_NEAR(RmsPhase(biased.series, 0.5, 2.0), i0, 0.02 * i0) << fidelity;
    auto max_error = [](const TimeSeries& ts) {
      double err = 0.0;
      const auto& c = ts.Get("cmd.position").values;
      const auto& x = ts.Get("test.ram.position").values;
      for (std::size_t i = 0; i < c.size(); ++i) err = std::max(err, std::fabs(c[i] - x[i]));
      return err;
    };
    EXPECT_NEAR(max_error(biased.series), max_error(healthy.series), 2e-5) << fidelity;
    EXPECT_LT(max_error(biased.series), 1e-3) << fidelity;
  }
  // Gain 0.5 in velocity mode at 0.2 m/s (754 rad/s, above the no-load speed): the speed
  // saturates where the line voltage g V meets the back-EMF and the resistive drop,
  // 2 ke w + 2 R I = g V, so w < g V / (2 ke) = 270 rad/s in both fidelities, and the two agree
  // to 15 % (full fidelity's six-step currents lag the commutation at speed; the reduced DC
  // equivalent is ideal).
  const std::string fast = R"(
configuration: single-actuator
duration: 0.6
logging: {rate: 500}
actuators: {test: {control_mode: velocity}}
parameters: {test.drive.max_speed: 1000, bed.master.max_velocity: 0.3}
profiles:
  velocity: {type: constant, value: -0.2}
faults:
  - {target: test.drive.voltage_command, kind: gain, value: 0.5}
)";
  const MotorParams m;
  const DriveParams d;
  const double limit = 0.5 * d.bus_voltage / (2.0 * m.ke);
  double speed[2];
  int k = 0;
  for (const char* fidelity : {"full", "reduced"}) {
    const RunResult r = RunYaml(fast, {std::string("fidelity=") + fidelity});
    speed[k] = std::fabs(Mean(r.series, "test.motor.speed", 0.3, 0.6));
    EXPECT_LT(speed[k], limit) << fidelity;
    EXPECT_GT(speed[k], 0.8 * limit) << fidelity;
    ++k;
  }
  EXPECT_NEAR(speed[1], speed[0], 0.15 * speed[0]);
}

// The supply's audit, from C dV/dt = i_s - i_inv - V / R_bleed - i_ch multiplied by V:
//   E_source = E_supply_loss + E_chopper + (E_cap(t) - E_cap(0)) + E_electrical,
// and the motor's: E_electrical = E_copper + E_friction + E_output + dE_stored + E_inductance.
// A sine against a large assisting force regenerates (the chopper, here at 275 V, conducts).
TEST(SimFidelity, EnergyBalanceIncludesTheCapacitorAndTheChopper) {
  const RunResult r = RunYaml(R"(
configuration: single-actuator
duration: 3
logging: {rate: 1000}
parameters: {test.supply.chopper_threshold: 275, test.supply.chopper_hysteresis: 3}
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.02, frequency: 1}
  load: {type: sine, offset: 3000, amplitude: 4000, frequency: 0.7}
)");
  const auto& ts = r.series;
  const double source = Last(ts, "test.energy.source");
  const double cap = Last(ts, "test.energy.capacitor") - First(ts, "test.energy.capacitor");
  const double chopper = Last(ts, "test.energy.chopper");
  const double supply_side =
      Last(ts, "test.energy.supply_loss") + chopper + cap + Last(ts, "test.energy.electrical");
  EXPECT_GT(chopper, 1.0);
  EXPECT_GT(Extreme(ts, "test.supply.bus_voltage", 0.0, 3.0, true), 275.0);
  EXPECT_NEAR(supply_side, source, 0.01 * source);
  const double motor_side = Last(ts, "test.energy.copper") + Last(ts, "test.energy.friction") +
                            Last(ts, "test.energy.output") + Last(ts, "test.energy.stored") -
                            First(ts, "test.energy.stored") + Last(ts, "test.energy.inductance");
  EXPECT_NEAR(motor_side + supply_side - Last(ts, "test.energy.electrical"), source, 0.01 * source);
}

// Through a step and a ramp of phase A's turns fraction: v = R i + d(L i)/dt + e keeps each
// phase's flux across a jump of L (up to the common star-point impulse), and the magnetic
// energy's change is the work of the inductance change, -int sum i^2/2 dL (energy.inductance).
// The audit E_in = E_copper + E_friction + E_output + dE_stored + E_inductance holds within
// 1 % of E_in, and across the step (one 100 us sample either side) its residual moves by less
// than 10 % of that work (before: the residual jumped by the whole magnetic-energy change,
// -12.4 mJ, with nothing to book it).
TEST(SimFidelity, EnergyBalanceThroughATurnsFractionStepAndRamp) {
  for (const char* profile :
       {"{shape: step, start: 0.5}", "{shape: ramp, start: 0.5, full: 0.52}"}) {
    const RunResult r = RunYaml(std::string(R"(
configuration: single-actuator
duration: 1
logging: {rate: 10000}
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.02, frequency: 1}
  load: {type: constant, value: 4000}
faults:
  - preset: winding-short
    phase: a
    severity: 0.5
    profile: )") + profile + "\n");
    const auto& ts = r.series;
    auto residual = [&](double t) {
      const auto& tt = ts.time();
      const std::size_t i =
          static_cast<std::size_t>(std::lower_bound(tt.begin(), tt.end(), t) - tt.begin());
      auto at = [&](const char* n) { return ts.Get(n).values[i]; };
      return at("test.energy.electrical") - at("test.energy.copper") - at("test.energy.friction") -
             at("test.energy.output") -
             (at("test.energy.stored") - First(ts, "test.energy.stored")) -
             at("test.energy.inductance");
    };
    const double work = std::fabs(Last(ts, "test.energy.inductance"));
    EXPECT_GT(work, 1e-4) << profile;  // the change's energy is not negligible
    if (std::string(profile).find("step") != std::string::npos) {
      EXPECT_LT(std::fabs(residual(0.50005) - residual(0.49985)), 0.1 * work) << profile;
    }
    const double e_in = Last(ts, "test.energy.electrical");
    EXPECT_NEAR(residual(1.0) + e_in, e_in, 0.01 * e_in) << profile;
  }
}

// A jam beyond the drive's torque stalls the actuator: 20 kN at the nut against r F = 5.3 N m
// and the drive's capacity k_t I_max = 3.5 N m, on the single actuator under a prescribed 1 kN
// (on the test bed the load EMA's velocity feed-forward drags a jammed ram along: jam.yaml). The
// jam is a torque r F s(r omega / v_s) on the screw (docs/model.md "Jam"): at the stall the motor
// is at its current limit, |s| <= (|tau| + r |F_ext| / eta_b) / (r F_jam), so its creep speed is
// at most (v_s / r) u with u = s / sqrt(1 - s^2) (s(u) = u / sqrt(1 + u^2)); the ram follows the
// screw (before, the jam acted on the ram's 8 kg, the explicit step was unstable there, the ram
// velocity scattered by 20-30 mm/s about r omega and a 20 kN jam did not stall the envelope's
// duty cycles); the tracking is lost; the energy audit holds with the jam's dissipation in
// energy.friction; and rk4 at 0.1 ms agrees with the implicit CVODE integrator.
TEST(SimFidelity, AJamBeyondTheDriveTorqueStallsTheActuator) {
  const EmaParams p;
  const double r = p.screw.lead / (2.0 * units::kPi * p.gearbox.ratio);
  const double f_jam = 20000.0, f_ext = 1000.0;
  const std::string yaml = R"(
configuration: single-actuator
duration: 3
logging: {rate: 2000}
solver: {method: rk4, step: 1.0e-4}
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.02, frequency: 0.5}
  load: {type: constant, value: 1000}
faults:
  - {preset: jam, force: 20000, profile: {shape: step, start: 1.0}}
)";
  const RunResult res = RunYaml(yaml);
  const auto& ts = res.series;
  const auto& tt = ts.time();
  const auto& w = ts.Get("test.motor.speed").values;
  const auto& v = ts.Get("test.ram.velocity").values;
  const auto& c = ts.Get("cmd.position").values;
  const auto& x = ts.Get("test.ram.position").values;
  double abs_speed = 0.0, chatter = 0.0, healthy = 0.0, lost = 0.0;
  int n = 0, nh = 0;
  for (std::size_t i = 0; i < ts.size(); ++i) {
    if (tt[i] >= 0.2 && tt[i] < 1.0) {
      healthy += std::fabs(w[i]);
      ++nh;
    }
    if (tt[i] >= 1.5) {
      abs_speed += std::fabs(w[i]);
      chatter += (v[i] - r * w[i]) * (v[i] - r * w[i]);
      lost = std::max(lost, std::fabs(c[i] - x[i]));
      ++n;
    }
  }
  ASSERT_GT(n, 1000);
  abs_speed /= n;
  healthy /= nh;
  chatter = std::sqrt(chatter / n);
  const double tau = MaxAbs(ts, "test.motor.torque", 1.5, 3.0);
  const double s = std::min(0.999, (tau + r * f_ext / p.screw.efficiency_backward) / (r * f_jam));
  const double creep = p.ram.smoothing_velocity / r * s / std::sqrt(1.0 - s * s);
  EXPECT_GT(healthy, 100.0);                // the sine moves the motor at ~150 rad/s mean
  EXPECT_LT(abs_speed, creep);               // stalled: creep only
  EXPECT_LT(chatter, 1.0e-3);                // m/s; before: 0.02-0.03
  EXPECT_GT(Mean(ts, "test.drive.current_limited", 1.5, 3.0), 0.8);
  EXPECT_GT(lost, 0.01);                     // m: tracking lost (healthy: micrometres)
  const double e_in = Last(ts, "test.energy.electrical");
  const double residual = e_in - Last(ts, "test.energy.copper") - Last(ts, "test.energy.friction") -
                          Last(ts, "test.energy.output") -
                          (Last(ts, "test.energy.stored") - First(ts, "test.energy.stored")) -
                          Last(ts, "test.energy.inductance");
  EXPECT_LT(std::fabs(residual), 0.01 * e_in);

  // rk4 at 0.1 ms against CVODE (BDF, stiff-safe) over the onset and the first 0.6 s of stall.
  const std::vector<std::string> shortrun = {"duration=1.6"};
  const RunResult a = RunYaml(yaml, shortrun);
  const RunResult b = RunYaml(yaml, {"duration=1.6", "solver.method=cvode"});
  for (const char* ch : {"test.motor.speed", "test.ram.position", "test.motor.torque"}) {
    const double ma = Mean(a.series, ch, 1.0, 1.6), mb = Mean(b.series, ch, 1.0, 1.6);
    EXPECT_NEAR(ma, mb, 0.02 * std::fabs(mb) + 1e-4) << ch;
  }
}

// Without the encoder the drive commutates from the Hall sectors (six-step; the angle between
// edges interpolated from the edge speed, inside the sector) and takes its speed from the Hall
// edges, 60 electrical degrees apart. Tracking holds within 1 mm; the RMS current is higher than
// with the encoder (measured 1.93 A against 1.46 A) because the edge speed is coarse near the
// sine's reversals (one edge per 2.6 ms at 50 rad/s) and the velocity loop's gain turns its
// steps into current; bound 1.5x. A stuck Hall sector freezes the commutation (the ram stops
// following), and edges displaced by 60 degrees (wrong-edge) commutate a sector early: the
// conducting pair is then half on its back-EMF flanks, so the same thrust needs more current.
TEST(SimFidelity, HallCommutationWithoutTheEncoder) {
  const std::string base = R"(
configuration: single-actuator
duration: 2
logging: {rate: 1000}
profiles:
  position: {type: sine, offset: 0.05, amplitude: 0.02, frequency: 1}
  load: {type: constant, value: 2000}
)";
  const std::string halls = "actuators: {test: {encoder: false}}\n";
  auto track = [](const TimeSeries& ts, double t0) {
    double err = 0.0;
    const auto& c = ts.Get("cmd.position").values;
    const auto& x = ts.Get("test.ram.position").values;
    for (std::size_t i = 0; i < ts.size(); ++i) {
      if (ts.time()[i] >= t0) err = std::max(err, std::fabs(c[i] - x[i]));
    }
    return err;
  };
  const RunResult encoder = RunYaml(base);
  const RunResult hall = RunYaml(base + halls);
  EXPECT_EQ(hall.series.Find("test.sensor.motor_angle"), nullptr);
  ASSERT_NE(hall.series.Find("test.sensor.hall_sector"), nullptr);
  EXPECT_EQ(Extreme(hall.series, "test.sensor.hall_sector", 0.0, 2.0, true), 5.0);
  EXPECT_EQ(Extreme(hall.series, "test.sensor.hall_sector", 0.0, 2.0, false), 0.0);
  EXPECT_LT(track(hall.series, 0.2), 1.0e-3);
  const double i_enc = RmsPhase(encoder.series, 0.5, 2.0);
  EXPECT_LT(RmsPhase(hall.series, 0.5, 2.0), 1.5 * i_enc);
  const RunResult stuck = RunYaml(base + halls + R"(faults:
  - {preset: hall-sensor, mode: stuck, profile: {shape: step, start: 1.0}}
)");
  EXPECT_GT(track(stuck.series, 1.0), 3.0e-3);
  const RunResult early = RunYaml(base + halls + R"(faults:
  - {preset: hall-sensor, mode: wrong-edge, value: 1.0471975511965976}
)");
  EXPECT_GT(RmsPhase(early.series, 0.5, 2.0), 1.2 * RmsPhase(hall.series, 0.5, 2.0));
}

}  // namespace
}  // namespace emaphm::ema
