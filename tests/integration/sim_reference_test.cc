// Reference behaviours of issue 2 on the bundled scenarios, asserted quantitatively.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "emaphm/ema/run.h"
#include "emaphm/ema/scenario.h"

namespace emaphm::ema {
namespace {

std::string ScenarioPath(const std::string& name) {
  return std::string(EMAPHM_SOURCE_DIR) + "/examples/scenarios/" + name + ".yaml";
}

RunResult RunNamed(const std::string& name, const std::vector<std::string>& sets = {}) {
  const Scenario s = LoadScenarioFile(ScenarioPath(name), sets);
  RunResult r = RunScenario(s);
  EXPECT_TRUE(r.summary.sim.ok()) << r.summary.sim.message;
  return r;
}

struct Window {
  const TimeSeries& ts;
  double t0, t1;
  template <class F>
  void ForEach(F f) const {
    const auto& t = ts.time();
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (t[i] >= t0 && t[i] < t1) f(i);
    }
  }
  double MaxAbsDiff(const char* a, const char* b) const {
    const auto& va = ts.Get(a).values;
    const auto& vb = ts.Get(b).values;
    double m = 0.0;
    ForEach([&](std::size_t i) { m = std::max(m, std::fabs(va[i] - vb[i])); });
    return m;
  }
  /// RMS of the three test-motor phase currents, optionally only where cmd.load > threshold.
  double RmsPhaseCurrent(double load_above = -1e300) const {
    const auto& a = ts.Get("test.motor.phase_a_current").values;
    const auto& b = ts.Get("test.motor.phase_b_current").values;
    const auto& c = ts.Get("test.motor.phase_c_current").values;
    const auto& load = ts.Get("cmd.load").values;
    double sq = 0.0;
    int n = 0;
    ForEach([&](std::size_t i) {
      if (load[i] <= load_above) return;
      sq += a[i] * a[i] + b[i] * b[i] + c[i] * c[i];
      n += 3;
    });
    return n ? std::sqrt(sq / n) : 0.0;
  }
  double Mean(const char* name) const {
    const auto& v = ts.Get(name).values;
    double s = 0.0;
    int n = 0;
    ForEach([&](std::size_t i) {
      s += v[i];
      ++n;
    });
    return s / n;
  }
  /// RMS of a - b over the window.
  double RmsDiff(const char* a, const char* b) const {
    const auto& va = ts.Get(a).values;
    const auto& vb = ts.Get(b).values;
    double sq = 0.0;
    int n = 0;
    ForEach([&](std::size_t i) {
      sq += (va[i] - vb[i]) * (va[i] - vb[i]);
      ++n;
    });
    return n ? std::sqrt(sq / n) : 0.0;
  }
  double At(const char* name, double t) const {
    const auto& v = ts.Get(name).values;
    const auto& tt = ts.time();
    const auto it = std::lower_bound(tt.begin(), tt.end(), t);
    return v[static_cast<std::size_t>(it - tt.begin())];
  }
};

TEST(SimReference, SineLoadStep) {
  const RunResult r = RunNamed("sine-load-step");
  const TimeSeries& ts = r.series;
  const Window before{ts, 10.0, 20.0}, after{ts, 22.0, 32.0}, all{ts, 1.0, 40.0};
  // Position is tracked throughout (the position loop closes on the LVDT, 1 um resolution).
  EXPECT_LT(all.MaxAbsDiff("cmd.position", "test.ram.position"), 0.5e-3);
  // The phase current steps in proportion to the load step: the load term dominates the
  // current (friction and inertia are small), so the RMS current ratio is close to the force
  // ratio 5000 / 1500 = 3.33, reduced a little by the load-independent part.
  const double ratio = after.RmsPhaseCurrent() / before.RmsPhaseCurrent();
  EXPECT_GT(ratio, 2.4);
  EXPECT_LT(ratio, 3.6);
  // Temperatures rise faster after the step: copper loss ~ I^2 grows ~10x.
  const double w_rate_before = (before.At("test.motor.winding_temperature", 19.9) -
                                before.At("test.motor.winding_temperature", 10.0)) / 9.9;
  const double w_rate_after = (after.At("test.motor.winding_temperature", 31.9) -
                               after.At("test.motor.winding_temperature", 22.0)) / 9.9;
  EXPECT_GT(w_rate_before, 0.0);
  EXPECT_GT(w_rate_after, 3.0 * w_rate_before);
  const double s_rate_before = (before.At("test.motor.surface_temperature", 19.9) -
                                before.At("test.motor.surface_temperature", 10.0)) / 9.9;
  const double s_rate_after = (after.At("test.motor.surface_temperature", 31.9) -
                               after.At("test.motor.surface_temperature", 22.0)) / 9.9;
  EXPECT_GT(s_rate_after, 3.0 * s_rate_before);
  // The load EMA tracks the load command (outside the step transient).
  const Window late{ts, 25.0, 40.0};
  EXPECT_LT(late.MaxAbsDiff("cmd.load", "bed.load_cell.force"), 500.0);
}

TEST(SimReference, PowerLoss) {
  const RunResult r = RunNamed("power-loss");
  const TimeSeries& ts = r.series;
  // The supply is lost at 8 s (power-loss preset: the source disconnected). The drive rides
  // through on its DC link, still tracking, until its undervoltage lockout (200 V; about 0.55 s
  // with 1 mF and this load); then the load EMA back-drives the dead test EMA, which retracts
  // although the command extends (+33 mm commanded from the lockout to 10 s).
  const auto& enabled = ts.Get("test.drive.enabled").values;
  double t_lock = 0.0;
  for (std::size_t i = 0; i < ts.size() && t_lock == 0.0; ++i) {
    if (ts.time()[i] > 8.0 && enabled[i] == 0.0) t_lock = ts.time()[i];
  }
  EXPECT_GT(t_lock, 8.0);
  EXPECT_LT(t_lock, 9.0);
  EXPECT_LT((Window{ts, 1.0, t_lock}).MaxAbsDiff("cmd.position", "test.ram.position"), 0.3e-3);
  const Window dead{ts, t_lock, 12.0};
  const double x_lock = dead.At("test.ram.position", t_lock);
  EXPECT_GT(dead.At("cmd.position", 10.0), x_lock + 0.02);
  EXPECT_LT(dead.At("test.ram.position", 10.0), x_lock - 1e-3);
  EXPECT_LT(dead.At("test.ram.position", 11.99), x_lock - 3e-3);
  EXPECT_LT(dead.Mean("test.motor.speed"), -1.0);
  // Phase currents stay non-zero, induced by back-EMF through the inverter.
  EXPECT_GT((Window{ts, 8.5, 12.0}).RmsPhaseCurrent(), 0.1);
  // Normal tracking resumes after power returns.
  EXPECT_LT((Window{ts, 14.0, 20.0}).MaxAbsDiff("cmd.position", "test.ram.position"), 0.3e-3);
}

TEST(SimReference, WindingShort) {
  const RunResult r = RunNamed("winding-short");
  const TimeSeries& ts = r.series;
  const Window healthy{ts, 2.0, 5.0}, mild{ts, 6.0, 20.0}, severe{ts, 26.0, 34.0},
      recovered{ts, 45.0, 50.0};
  // Mild short: current rises to compensate for the lower torque constant, tracking holds.
  EXPECT_GT(mild.RmsPhaseCurrent(5000.0), 1.04 * healthy.RmsPhaseCurrent(5000.0));
  EXPECT_LT(mild.MaxAbsDiff("cmd.position", "test.ram.position"), 0.5e-3);
  // Severe short: the drive's current limit is reached and the position deviates.
  EXPECT_GT(severe.Mean("test.drive.current_limited"), 3.0 * healthy.Mean("test.drive.current_limited"));
  EXPECT_GT(severe.MaxAbsDiff("cmd.position", "test.ram.position"), 1.0e-3);
  // Normal motion resumes when the fault is removed.
  EXPECT_LT(recovered.MaxAbsDiff("cmd.position", "test.ram.position"), 0.3e-3);
  // The fault truth channel carries the effective turns fraction.
  EXPECT_NEAR((Window{ts, 10.0, 11.0}).Mean("fault.test.motor.phase_a.turns_fraction.gain"), 0.76,
              1e-9);
}

// The fixed-step RK4 at the current-loop period against CVODE (BDF, rtol 1e-6) on the same
// sampled-data system: the controllers sample the same instants, so the two agree to the
// integration error. Tolerances: 1e-6 m on ram position, 2 % RMS on phase current.
TEST(SimReference, Rk4AgreesWithCvode) {
  const std::vector<std::string> common = {"duration=0.3", "logging.rate=10000"};
  auto sets = common;
  const RunResult a = RunNamed("single-actuator", sets);
  sets.push_back("solver.method=cvode");
  sets.push_back("solver.rtol=1e-7");
  sets.push_back("solver.atol=1e-9");
  const RunResult b = RunNamed("single-actuator", sets);
  const auto& xa = a.series.Get("test.ram.position").values;
  const auto& xb = b.series.Get("test.ram.position").values;
  const auto& ia = a.series.Get("test.motor.phase_a_current").values;
  const auto& ib = b.series.Get("test.motor.phase_a_current").values;
  ASSERT_EQ(xa.size(), xb.size());
  // Quantized sensors can flip a count where the two trajectories differ by round-off, which
  // moves a commutation by one sample and the current samples around it: compare the RMS
  // currents of the two runs, not sample by sample.
  double dx = 0.0, ia2 = 0.0, ib2 = 0.0;
  for (std::size_t i = 0; i < xa.size(); ++i) {
    dx = std::max(dx, std::fabs(xa[i] - xb[i]));
    ia2 += ia[i] * ia[i];
    ib2 += ib[i] * ib[i];
  }
  EXPECT_LT(dx, 1e-6);
  EXPECT_NEAR(std::sqrt(ib2), std::sqrt(ia2), 0.01 * std::sqrt(ia2));
}

// Reduced fidelity (quasi-static electrics, rigid drivetrain, 2 ms step) against full fidelity
// on the default scenario: ram position within 0.2 mm, RMS phase current within 5 %, winding
// temperature rise within 5 %; with RK3 (the reduced default) and with RK4, which agree with
// each other to 20 um and 1 %.
TEST(SimReference, ReducedAgreesWithFull) {
  const RunResult full = RunNamed("landing-gear", {"duration=10"});
  const Window wf{full.series, 2.0, 10.0};
  std::vector<RunResult> reduced;
  for (const char* method : {"solver.method=rk3", "solver.method=rk4"}) {
    reduced.push_back(RunNamed("landing-gear", {"duration=10", "fidelity=reduced",
                                                "solver.step=2e-3", "logging.rate=500", method}));
    const Window wr{reduced.back().series, 2.0, 10.0};
    EXPECT_NEAR(wr.RmsPhaseCurrent(), wf.RmsPhaseCurrent(), 0.05 * wf.RmsPhaseCurrent()) << method;
    const double rise_f = wf.At("test.motor.winding_temperature", 9.99) - 293.15;
    const double rise_r = wr.At("test.motor.winding_temperature", 9.99) - 293.15;
    EXPECT_NEAR(rise_r, rise_f, 0.05 * rise_f) << method;
    for (double t : {3.0, 5.5, 8.0, 9.5}) {
      EXPECT_NEAR(wr.At("test.ram.position", t), wf.At("test.ram.position", t), 0.2e-3)
          << method << " " << t;
    }
    // The mean load agrees; its ripple does not (loops at 500 Hz instead of 2 kHz, docs/model.md):
    // RMS load-tracking error 48 N in full fidelity, 241 N (RK3) and 262 N (RK4) in reduced.
    EXPECT_NEAR(wr.Mean("bed.load_cell.force"), wf.Mean("bed.load_cell.force"), 5.0) << method;
    EXPECT_LT(wf.RmsDiff("bed.load_cell.force", "cmd.load"), 60.0);
    EXPECT_LT(wr.RmsDiff("bed.load_cell.force", "cmd.load"), 300.0) << method;
  }
  const Window w3{reduced[0].series, 2.0, 10.0}, w4{reduced[1].series, 2.0, 10.0};
  EXPECT_EQ(reduced[0].summary.sim.derivative_evaluations * 4,
            reduced[1].summary.sim.derivative_evaluations * 3);
  EXPECT_NEAR(w3.RmsPhaseCurrent(), w4.RmsPhaseCurrent(), 0.01 * w4.RmsPhaseCurrent());
  for (double t : {3.0, 5.5, 8.0, 9.5}) {
    EXPECT_NEAR(w3.At("test.ram.position", t), w4.At("test.ram.position", t), 20e-6) << t;
  }
}

// Without solver settings, reduced fidelity integrates with RK3 at 2 ms, full with RK4 at the
// current-loop period.
TEST(SimReference, SolverDefaultsFollowTheFidelity) {
  const Scenario r = LoadScenarioString("fidelity: reduced\nduration: 1\n", "r.yaml");
  EXPECT_EQ(r.sim.integrator.kind, sim::IntegratorKind::kRk3);
  EXPECT_DOUBLE_EQ(r.sim.step, 2.0e-3);
  const Scenario f = LoadScenarioString("fidelity: full\nduration: 1\n", "f.yaml");
  EXPECT_EQ(f.sim.integrator.kind, sim::IntegratorKind::kRk4);
  EXPECT_DOUBLE_EQ(f.sim.step, 1.0e-4);
  const Scenario m = LoadScenarioString(
      "fidelity: reduced\nduration: 1\nsolver: {method: rk4}\nlogging: {rate: 100}\n", "m.yaml");
  EXPECT_EQ(m.sim.integrator.kind, sim::IntegratorKind::kRk4);
}

}  // namespace
}  // namespace emaphm::ema
