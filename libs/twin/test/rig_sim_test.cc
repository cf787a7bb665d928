#include "emaphm/twin/rig_sim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "emaphm/core/error.h"
#include "emaphm/twin/rig_params.h"

namespace emaphm::twin {
namespace {

RigParams Example() { return LoadRigParams(EMAPHM_SOURCE_DIR "/examples/twin/cranfield-rig.yaml"); }

double Mean(const std::vector<double>& v, std::size_t a, std::size_t b) {
  double s = 0.0;
  for (std::size_t k = a; k < b; ++k) s += v[k];
  return s / static_cast<double>(b - a);
}

TEST(RigSim, SetPointIsTheRecordedTrapezoid) {
  const ProfileParams pr;
  // The shipped files: 20.96 mm at t = 0, +0.96 mm per sample, 140 mm from 4.96 s to 7.96 s.
  EXPECT_NEAR(SetPoint(pr, 0.0), 0.02096, 1e-12);
  EXPECT_NEAR(SetPoint(pr, 0.04), 0.02192, 1e-12);
  EXPECT_NEAR(SetPoint(pr, 4.96), 0.140, 1e-12);
  EXPECT_NEAR(SetPoint(pr, 7.96), 0.140, 1e-12);
  EXPECT_NEAR(SetPoint(pr, 8.0), 0.13904, 1e-12);
  EXPECT_NEAR(SetPoint(pr, 12.92), 0.02096, 1e-12);
}

TEST(RigSim, RecordsAsTheRigDoesAndTracksTheRamp) {
  RigParams p = Example();
  const SimulatedCycle s = SimulateRigCycle(p, {.load = 392.3, .noise = false});
  ASSERT_EQ(s.cycle.size(), 324u);
  EXPECT_NEAR(s.cycle.time[323], 12.92, 1e-12);
  EXPECT_FALSE(s.pulled_out);
  // PI loop on an integrating plant: the ramp's error vanishes at constant speed.
  EXPECT_LT(std::fabs(Mean(s.position_error, 60, 120)), 5e-5);
  EXPECT_LT(std::fabs(Mean(s.position_error, 260, 320)), 5e-5);
  // ... and the start of each movement lags by about v / K_p or more before the integral acts.
  EXPECT_GT(s.position_error[8], 0.5 * 0.024 / p.controller.kp);
  EXPECT_LT(s.position_error[210], -0.5 * 0.024 / p.controller.kp);
}

// At constant speed v the supply current is the power balance of the drive:
//   i_s = (P_q + (R I^2 + F_ax v + b_r omega^2) / eta_d) / V_bus,  F_ax = F_f(v) - F_ext.
TEST(RigSim, SteadyCurrentIsThePowerBalance) {
  RigParams p = Example();
  p.drive.supply_current_limit = 0.0;
  const double load = 196.1;
  const SimulatedCycle s = SimulateRigCycle(p, {.load = load, .noise = false});
  const double v = 0.024, omega = v / (p.screw.lead / (2 * std::numbers::pi));
  const auto& f = p.friction;
  auto expected = [&](double coulomb, double dir) {
    const double f_ax = (coulomb + f.load_coefficient * load) * dir + f.viscous * v * dir - load;
    const double power = p.motor.resistance * std::pow(p.drive.run_current, 2) +
                         f_ax * v * dir + f.rotor_damping * omega * omega;
    return (p.drive.quiescent_power + power / p.drive.efficiency) / p.drive.bus_voltage;
  };
  EXPECT_NEAR(Mean(s.cycle.current, 60, 120), expected(f.coulomb_extend, 1.0), 2e-3);
  EXPECT_NEAR(Mean(s.cycle.current, 260, 320), expected(f.coulomb_retract, -1.0), 2e-3);
  const double hold = (p.drive.quiescent_power +
                       p.motor.resistance * std::pow(p.drive.run_current, 2) / p.drive.efficiency) /
                      p.drive.bus_voltage;
  EXPECT_NEAR(Mean(s.cycle.current, 180, 199), hold, 5e-3);
}

// Friction along the stroke adds (F_1 P1(xi) + F_2 P2(xi)) v / (eta_d V) to the supply current
// at the nut's stroke coordinate xi = 2 (x - low) / (high - low) - 1.
TEST(RigSim, StrokeFrictionFollowsItsLegendreProfile) {
  RigParams p = Example();
  p.drive.supply_current_limit = 0.0;
  const SimulatedCycle base = SimulateRigCycle(p, {.load = 196.1, .noise = false});
  p.friction.stroke_slope = 100.0;
  p.friction.stroke_curvature = 60.0;
  const SimulatedCycle s = SimulateRigCycle(p, {.load = 196.1, .noise = false});
  const double per_newton = 0.024 / (p.drive.efficiency * p.drive.bus_voltage);
  for (std::size_t k = 40; k < 120; k += 10) {
    const double xi = 2.0 * (s.cycle.position[k] - p.profile.low) / (p.profile.high - p.profile.low) - 1.0;
    const double df = 100.0 * xi + 60.0 * 0.5 * (3.0 * xi * xi - 1.0);
    EXPECT_NEAR(s.cycle.current[k] - base.cycle.current[k], df * per_newton, 2e-3) << k;
  }
}

TEST(RigSim, SupplyCurrentLimitCapsTheDriveCurrent) {
  RigParams p = Example();
  p.drive.supply_current_limit = 0.0;
  const SimulatedCycle free = SimulateRigCycle(p, {.load = -392.3, .noise = false});
  const double unlimited = Mean(free.cycle.current, 60, 120);
  p.drive.supply_current_limit = unlimited - 0.1;
  const SimulatedCycle s = SimulateRigCycle(p, {.load = -392.3, .noise = false});
  EXPECT_NEAR(Mean(s.cycle.current, 60, 120), unlimited - 0.1, 5e-3);
  EXPECT_NEAR(Mean(s.cycle.current, 260, 320), Mean(free.cycle.current, 260, 320), 2e-3);
  EXPECT_FALSE(s.pulled_out);  // the lowered amplitude still carries the load
}

TEST(RigSim, PullsOutWhenTheLoadExceedsThePeakThrust) {
  RigParams p = Example();
  p.drive.supply_current_limit = 0.0;
  p.friction = {.coulomb_extend = 0, .coulomb_retract = 0, .load_coefficient = 0, .viscous = 0,
                .rotor_damping = 0.001};
  // Peak thrust k I / r = 0.65 * 4 / (5 mm / 2 pi) = 3267 N.
  const double peak = p.motor.torque_constant * p.drive.run_current /
                      (p.screw.lead / (2 * std::numbers::pi));
  EXPECT_NEAR(peak, 3267.3, 0.5);
  EXPECT_FALSE(SimulateRigCycle(p, {.load = -0.7 * peak, .noise = false}).pulled_out);
  EXPECT_TRUE(SimulateRigCycle(p, {.load = -1.1 * peak, .noise = false}).pulled_out);
}

TEST(RigSim, FullElectricalModelAgreesWithTheIdealCurrentDriveAtThisSpeed) {
  RigParams p = Example();
  const SimulatedCycle ideal = SimulateRigCycle(p, {.load = 196.1, .noise = false});
  p.electrical = Electrical::kFull;
  p.step = 2.0e-5;
  const SimulatedCycle full = SimulateRigCycle(p, {.load = 196.1, .noise = false});
  // Back-EMF plus L di/dt need sqrt((R I + k w)^2 + (N_r w L I)^2) ~ 40 V < 48 V: the drive
  // still regulates, so the two agree on position within 50 um (a fifth of the sensor noise) and, at constant speed, on the
  // mean supply current within 5 % (the full model's transients differ: its back-EMF damps the
  // rotor-on-field resonance that the ideal model leaves to b_r).
  for (std::size_t k = 0; k < ideal.cycle.size(); k += 7) {
    EXPECT_NEAR(full.position_error[k], ideal.position_error[k], 5e-5) << k;
  }
  for (auto [a, b] : {std::pair{60, 120}, std::pair{260, 320}, std::pair{170, 199}}) {
    const double mi = Mean(ideal.cycle.current, a, b), mf = Mean(full.cycle.current, a, b);
    EXPECT_NEAR(mf, mi, 0.05 * mi) << a;
  }
}

TEST(RigSim, SameSeedSameCycleOtherSeedOtherNoise) {
  const RigParams p = Example();
  const auto a = SimulateRigCycle(p, {.load = 196.1, .seed = 7});
  const auto b = SimulateRigCycle(p, {.load = 196.1, .seed = 7});
  const auto c = SimulateRigCycle(p, {.load = 196.1, .seed = 8});
  EXPECT_EQ(a.cycle.position, b.cycle.position);
  EXPECT_EQ(a.cycle.current, b.cycle.current);
  EXPECT_NE(a.cycle.current, c.cycle.current);
}

TEST(RigParams, BadConfigurationNamesFileLineAndKey) {
  try {
    (void)ParseRigParams("motor:\n  resistence: 0.5\n", "rig.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("rig.yaml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("resistance"), std::string::npos) << e.what();
  }
  try {
    (void)ParseRigParams("profile:\n  low: 0.1\n  high: 0.05\n", "rig.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trapezoid"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("rig.yaml:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("profile.high"), std::string::npos) << e.what();
  }
  try {
    (void)ParseRigParams("screw:\n  lead: -1\n", "rig.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("screw.lead"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)ParseRigParams("electrical: exact\n", "rig.yaml"), InputError);
}

}  // namespace
}  // namespace emaphm::twin
