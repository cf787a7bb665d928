#include "emaphm/twin/rig_sim.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "emaphm/core/error.h"
#include "emaphm/core/waveforms.h"
#include "emaphm/twin/nut.h"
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

double NoFriction(double) { return 0.0; }
const auto kNoFriction = NoFriction;

// Across the play under a constant force F the nut flies freely, x = -b/2 + F t^2 / (2 m), and
// reaches the far flank after t_f = sqrt(2 m b / F) at v_i = sqrt(2 F b / m); without damping
// (e = 1) it then compresses the contact to F / k + sqrt((F / k)^2 + m v_i^2 / k) (energy).
TEST(Nut, FreeFlightAcrossThePlayAndTheTakeUp) {
  const double b = 1.0e-3, k = 1.0e7, F = 50.0, h = 1.0e-7;
  LoadTrainParams train{.nut_mass = 2.0, .restitution = 1.0};
  NutState s{.x = -0.5 * b, .v = 0.0, .load_force = F};
  const NutInputs in{.external_load = F};
  const double t_f = std::sqrt(2.0 * train.nut_mass * b / F);
  const double v_i = std::sqrt(2.0 * F * b / train.nut_mass);
  double t = 0.0, arrival = -1.0, deepest = 0.0, largest_force = 0.0;
  while (t < t_f + 0.01) {
    const double f_b = StepNut(train, MakeNutContact(train, k, b), in, kNoFriction, h, &s).ball_force;
    t += h;
    if (arrival < 0.0 && s.x >= 0.5 * b) {
      arrival = t;
      EXPECT_NEAR(s.v, v_i, 1e-4 * v_i);
    }
    if (arrival < 0.0) {
      EXPECT_EQ(f_b, 0.0);
    }
    deepest = std::max(deepest, s.x - 0.5 * b);
    largest_force = std::max(largest_force, -f_b);
  }
  EXPECT_NEAR(arrival, t_f, 1e-5 * t_f);
  const double d = F / k + std::sqrt(std::pow(F / k, 2) + train.nut_mass * v_i * v_i / k);
  EXPECT_NEAR(deepest, d, 1e-3 * d);
  EXPECT_NEAR(largest_force, k * d, 1e-3 * k * d);
}

// A free nut hitting the flank at v_0 rebounds at -e v_0 after half a damped period
// pi / (omega_0 sqrt(1 - zeta^2)), omega_0 = sqrt(k / m), zeta = -ln e / sqrt(pi^2 + ln^2 e).
TEST(Nut, TakeUpReboundsAtTheRestitution) {
  const double b = 1.0e-3, k = 3.6e6, v0 = 0.01, h = 1.0e-7;
  const LoadTrainParams train{.nut_mass = 2.0, .restitution = 0.5};
  NutState s{.x = 0.5 * b, .v = v0};
  bool contact = false;
  double start = 0.0, t = 0.0;
  while (t < 0.05) {
    (void)StepNut(train, MakeNutContact(train, k, b), {}, kNoFriction, h, &s);
    t += h;
    if (!contact && s.x > 0.5 * b) {
      contact = true;
      start = t;
    } else if (contact && s.x <= 0.5 * b) {
      break;
    }
  }
  const double l = std::log(0.5);
  const double zeta = -l / std::sqrt(std::numbers::pi * std::numbers::pi + l * l);
  EXPECT_NEAR(zeta, 0.2155, 1e-4);
  EXPECT_NEAR(ContactDamping(k, 2.0, 0.5), 2.0 * zeta * std::sqrt(k * 2.0), 1e-9);
  EXPECT_NEAR(s.v, -0.5 * v0, 2e-3 * v0);
  const double half_period = std::numbers::pi / (std::sqrt(k / 2.0) * std::sqrt(1 - zeta * zeta));
  EXPECT_NEAR(t - start, half_period, 1e-6);
}

// The load actuator follows the nut: at constant speed F_L = F_ext; under a constant
// acceleration a the load cell's force falls behind by k_L a / omega_L^2 (apparent mass).
TEST(Nut, LoadTrainLagsByItsApparentMassUnderAcceleration) {
  const double k = 3.6e6, a = 0.1, h = 2.0e-5, F = 196.1;
  const LoadTrainParams train{.nut_mass = 2.0, .cell_stiffness = 2.0e7, .bandwidth = 125.0};
  NutState s = NutAtRest(k, 0.0, 0.0, F);
  double t = 0.0;
  for (; t < 0.3; t += h) {
    const NutInputs in{.screw = 0.5 * a * t * t, .screw_velocity = a * t, .external_load = F};
    (void)StepNut(train, MakeNutContact(train, k, 0.0), in, kNoFriction, h, &s);
  }
  EXPECT_NEAR(s.load_force - F, -2.0e7 * a / (125.0 * 125.0), 1.0);  // -128 N
  const double v = a * t;
  for (double t2 = 0.0; t2 < 0.3; t2 += h) {
    const NutInputs in{.screw = 0.5 * a * t * t + v * t2, .screw_velocity = v, .external_load = F};
    (void)StepNut(train, MakeNutContact(train, k, 0.0), in, kNoFriction, h, &s);
  }
  EXPECT_NEAR(s.load_force, F, 0.5);
}

// The screw-side friction F_f acts at the flank: in slow motion F_b = -F_ext whatever the
// direction, the screw carries F_f + F_b, and x_n = r theta - (F_f + F_b) / k + b / 2 (the load
// holds the nut on the same flank both ways).
TEST(Nut, FrictionAtTheFlankLeavesTheNutOnItsFlank) {
  const double k = 3.6e6, b = 1.432e-3, F = 196.1, h = 1.0e-4;
  const LoadTrainParams train;
  const auto coulomb = [](double v) { return 400.0 * SmoothSign(v / 1e-3); };
  for (double v : {0.024, -0.024}) {
    NutState s = NutAtRest(k, b, 0.0, F);
    NutStep step;
    double screw = 0.0;
    for (int i = 0; i < 20000; ++i) {
      step = StepNut(train, MakeNutContact(train, k, b),
                     {.screw = screw, .screw_velocity = v, .external_load = F}, coulomb, h, &s);
      screw += h * v;  // the step took the screw from screw to screw + h v
    }
    const double f = v > 0 ? 400.0 : -400.0;
    EXPECT_NEAR(step.ball_force, -F, 0.5) << v;
    EXPECT_NEAR(step.screw_load, f - F, 1.0) << v;
    EXPECT_NEAR(s.x, screw - (f - F) / k + 0.5 * b, 1e-6) << v;
  }
}

// The play is crossed only where the nut-side force reverses. At +20 kgf the load holds the nut
// on one flank through both movements (the friction acts on the screw side), so 1.43 mm of play
// leaves the tracking as it was; with no load and a seal drag the nut crosses at each reversal
// and the loop sees a step of up to b.
TEST(RigSim, TheLoadKeepsThePlayClosed) {
  RigParams p = Example();
  RigParams loose = p;
  loose.screw.backlash = 1.432e-3;
  const auto h = SimulateRigCycle(p, {.load = 196.1, .noise = false});
  const auto bl = SimulateRigCycle(loose, {.load = 196.1, .noise = false});
  double largest = 0.0;
  for (std::size_t k = 0; k < h.position_error.size(); ++k) {
    largest = std::max(largest, std::fabs(bl.position_error[k] - h.position_error[k]));
  }
  EXPECT_LT(largest, 0.02 * loose.screw.backlash);
  p.friction.seal_drag = loose.friction.seal_drag = 50.0;
  const auto h0 = SimulateRigCycle(p, {.load = 0.0, .noise = false});
  const auto bl0 = SimulateRigCycle(loose, {.load = 0.0, .noise = false});
  largest = 0.0;
  for (std::size_t k = 0; k < h0.position_error.size(); ++k) {
    largest = std::max(largest, std::fabs(bl0.position_error[k] - h0.position_error[k]));
  }
  EXPECT_GT(largest, 0.5 * loose.screw.backlash);
  EXPECT_LT(largest, 1.5 * loose.screw.backlash);
  // Through a load train of apparent mass M = k_L / omega_L^2 the load force drops by M a while
  // the nut accelerates: the play stays closed at +20 kgf while M a_max < 196 N (M = 222 kg,
  // 67 N) and opens when it exceeds it (M = 8000 kg, 2400 N at a_max = 0.3 m/s^2).
  p.friction.seal_drag = loose.friction.seal_drag = 0.0;
  for (double bandwidth : {300.0, 50.0}) {
    p.load_train = loose.load_train = {.cell_stiffness = 2.0e7, .bandwidth = bandwidth};
    const auto ht = SimulateRigCycle(p, {.load = 196.1, .noise = false});
    const auto blt = SimulateRigCycle(loose, {.load = 196.1, .noise = false});
    largest = 0.0;
    for (std::size_t k = 0; k < ht.position_error.size(); ++k) {
      largest = std::max(largest, std::fabs(blt.position_error[k] - ht.position_error[k]));
    }
    if (bandwidth > 100.0) {
      EXPECT_LT(largest, 0.02 * loose.screw.backlash);
    } else {
      EXPECT_GT(largest, 0.3 * loose.screw.backlash);
    }
  }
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
