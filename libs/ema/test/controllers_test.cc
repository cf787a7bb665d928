// Each controller block (controllers.h) against one step of its difference equation, worked by
// hand beside the expected numbers.
#include <gtest/gtest.h>

#include <cmath>

#include "emaphm/ema/controllers.h"

namespace emaphm::ema {
namespace {

constexpr double kPi = 3.141592653589793;

// theta_e = pi/3 lies in six-step sector 0: phase a on its +1 flat top, b on its -1 flat top,
// c at the middle of a flank, so f = (1, -1, 0) and the commutation g = (1, -1, 0).
DriveParams Drive() {
  DriveParams p;  // kp 6 V/A, ki 7200 V/(A s), ff weight 1
  p.bus_voltage = 270.0;
  return p;
}

CurrentLoopState Integrators(double a, double b, double c) {
  CurrentLoopState s;
  s.xi[0] = a;
  s.xi[1] = b;
  s.xi[2] = c;
  return s;
}

TEST(CurrentLoop, StepMatchesThePiLawInsideTheBus) {
  double f[3], g[3];
  ShapesAndCommutation(BackEmfShape::kTrapezoidal, kPi / 3, f, g);
  ASSERT_NEAR(f[0], 1.0, 1e-12);
  ASSERT_NEAR(f[1], -1.0, 1e-12);
  ASSERT_NEAR(f[2], 0.0, 1e-12);
  ASSERT_EQ(g[0], 1.0);
  ASSERT_EQ(g[1], -1.0);
  ASSERT_EQ(g[2], 0.0);
  // I* = 2 A, i = (1.5, -1.8, 0.1) A: e = (0.5, -0.2, -0.1) A.
  // Feed-forward 1 * 0.25 V s/rad * 100 rad/s = 25 V times f.
  // u = 6 e + xi + 25 f = (3 + 1 + 25, -1.2 - 2 - 25, -0.6 + 0.5) = (29, -28.2, -0.1) V.
  // Common mode (29 - 28.2) / 2 = 0.4 V; span 57.2 V < 270 V, so v = u - 0.4.
  // xi+ = xi + 1e-4 * 7200 * e = (1.36, -2.144, 0.428) V (no saturation, no back-calculation).
  CurrentLoopState s = Integrators(1.0, -2.0, 0.5);
  const double i_meas[3] = {1.5, -1.8, 0.1};
  double v[3];
  const bool saturated = CurrentLoopStep(Drive(), BackEmfShape::kTrapezoidal, 1e-4, 0.25, 2.0,
                                         i_meas, 100.0, kPi / 3, &s, v);
  EXPECT_FALSE(saturated);
  EXPECT_NEAR(v[0], 28.6, 1e-12);
  EXPECT_NEAR(v[1], -28.6, 1e-12);
  EXPECT_NEAR(v[2], -0.5, 1e-12);
  EXPECT_NEAR(s.xi[0], 1.36, 1e-12);
  EXPECT_NEAR(s.xi[1], -2.144, 1e-12);
  EXPECT_NEAR(s.xi[2], 0.428, 1e-12);
}

TEST(CurrentLoop, BusSaturationScalesTheVoltagesAndBacksOffTheIntegrators) {
  // The same sample with a 40 V bus: span 57.2 V > 40 V, scale 40 / 57.2, so
  // v = (28.6, -28.6, -0.5) * 40 / 57.2 = (20, -20, -0.34965...) V; back-calculation with
  // ki/kp = 1200 on v - (u - c) = (-8.6, 8.6, 0.15035...) V:
  //   xi_a+ = 1 + 1e-4 (7200 * 0.5 + 1200 * (-8.6)) = 0.328,
  //   xi_b+ = -2 + 1e-4 (7200 * (-0.2) + 1200 * 8.6) = -1.112.
  DriveParams p = Drive();
  p.bus_voltage = 40.0;
  CurrentLoopState s = Integrators(1.0, -2.0, 0.5);
  const double i_meas[3] = {1.5, -1.8, 0.1};
  double v[3];
  EXPECT_TRUE(CurrentLoopStep(p, BackEmfShape::kTrapezoidal, 1e-4, 0.25, 2.0, i_meas, 100.0,
                              kPi / 3, &s, v));
  EXPECT_NEAR(v[0], 20.0, 1e-12);
  EXPECT_NEAR(v[1], -20.0, 1e-12);
  EXPECT_NEAR(v[2], -0.5 * 40.0 / 57.2, 1e-12);
  EXPECT_NEAR(v[0] - v[1], p.bus_voltage, 1e-12);  // the span is the bus
  EXPECT_NEAR(s.xi[0], 0.328, 1e-12);
  EXPECT_NEAR(s.xi[1], -1.112, 1e-12);
  EXPECT_NEAR(s.xi[2], 0.5 + 1e-4 * (7200.0 * -0.1 + 1200.0 * 0.5 * (1.0 - 40.0 / 57.2)), 1e-12);
  // The integrators are bounded by the bus.
  s.xi[0] = 39.99;
  const double big[3] = {-1000.0, 0.0, 0.0};
  (void)CurrentLoopStep(p, BackEmfShape::kTrapezoidal, 1e-4, 0.25, 2.0, big, 0.0, kPi / 3, &s, v);
  EXPECT_EQ(s.xi[0], 40.0);
}

TEST(DriveProtection, UndervoltageLockoutWithHysteresisAndALatchedTrip) {
  DriveParams p;  // lockout below 200 V, release above 230 V
  p.trip_current = 12.0;
  p.trip_reset_time = 0.1;
  DriveProtectionState s;
  const double ok[3] = {5.0, -5.0, 0.0};
  EXPECT_TRUE(DriveProtectionStep(p, 0.0, 270.0, ok, &s));
  EXPECT_FALSE(DriveProtectionStep(p, 0.1, 199.0, ok, &s));  // below the trip level
  EXPECT_FALSE(DriveProtectionStep(p, 0.2, 220.0, ok, &s));  // inside the hysteresis band
  EXPECT_TRUE(s.undervoltage);
  EXPECT_TRUE(DriveProtectionStep(p, 0.3, 231.0, ok, &s));   // released
  EXPECT_TRUE(DriveProtectionStep(p, 0.4, 220.0, ok, &s));   // stays on inside the band
  // An over-current latches the inverter off for the reset time, then it comes back.
  const double high[3] = {-12.5, 6.0, 6.5};
  EXPECT_FALSE(DriveProtectionStep(p, 1.0, 270.0, high, &s));
  EXPECT_TRUE(s.tripped);
  EXPECT_FALSE(DriveProtectionStep(p, 1.0999, 270.0, ok, &s));
  EXPECT_TRUE(DriveProtectionStep(p, 1.1, 270.0, ok, &s));
  // No trip without a threshold.
  p.trip_current = 0.0;
  DriveProtectionState none;
  EXPECT_TRUE(DriveProtectionStep(p, 0.0, 270.0, high, &none));
}

TEST(Rejoin, ReferenceMovesWithTheRamAndRejoinsCriticallyDamped) {
  MasterParams m;  // rejoin time 0.25 s: w = 4 1/s
  const double T = 5e-4;
  RejoinState s;
  // With authority and no outage the reference is the command.
  RejoinOutput o = RejoinStep(m, T, true, 0.05, 0.02, 0.1, 0.049, 0.0, &s);
  EXPECT_EQ(o.reference, 0.05);
  EXPECT_EQ(o.rate, 0.02);
  EXPECT_EQ(o.acceleration, 0.1);
  // Outage: the reference is the measured position and velocity (the ram back-driven at
  // -1 mm/s); g = 0.045 - 0.06 = -0.015 m, dg/dt = -0.001 - 0.02 = -0.021 m/s.
  o = RejoinStep(m, T, false, 0.06, 0.02, 0.0, 0.045, -0.001, &s);
  EXPECT_TRUE(s.active);
  EXPECT_EQ(o.reference, 0.045);
  EXPECT_EQ(o.rate, -0.001);
  // Restored: d2g/dt2 = -2 * 4 * (-0.021) - 16 * (-0.015) = 0.408 m/s^2,
  // dg/dt+ = -0.021 + 5e-4 * 0.408 = -0.020796 m/s, g+ = -0.015 + 5e-4 * (-0.020796)
  // = -0.015010398 m: x_ref = 0.044989602 m, rate 0.02 - 0.020796 = -7.96e-4 m/s (continuous
  // with the ram's -1 mm/s), acceleration 0.408 m/s^2.
  o = RejoinStep(m, T, true, 0.06, 0.02, 0.0, 0.045, -0.001, &s);
  EXPECT_NEAR(o.acceleration, 0.408, 1e-12);
  EXPECT_NEAR(o.rate, -7.96e-4, 1e-12);
  EXPECT_NEAR(o.reference, 0.044989602, 1e-12);
  // After 40 time constants the gap is gone and the reference is the command again.
  for (int n = 0; n < 20000; ++n) o = RejoinStep(m, T, true, 0.06, 0.0, 0.0, 0.06, 0.0, &s);
  EXPECT_FALSE(s.active);
  EXPECT_EQ(o.reference, 0.06);
}

TEST(VelocityLoop, SpeedFromAngleDifferencesAndPiWithConditionalIntegration) {
  DriveParams p;  // kp 0.25 A s/rad, ki 20 A/rad, limit 7 A
  const double T = 5e-4;
  // theta 1.0 -> 1.05 rad over 0.5 ms: w = 100 rad/s. w* = 110: e = 10, u = 2.5 + 0.3 = 2.8 A,
  // xi+ = 0.3 + 5e-4 * 20 * 10 = 0.4 A.
  VelocityLoopState s;
  s.xi = 0.3;
  s.theta_prev = 1.0;
  VelocityLoopOutput out = VelocityLoopStep(p, T, 1.05, false, 110.0, 0.0, &s);
  EXPECT_NEAR(out.omega_meas, 100.0, 1e-9);
  EXPECT_NEAR(out.i_cmd, 2.8, 1e-9);
  EXPECT_FALSE(out.saturated);
  EXPECT_NEAR(s.xi, 0.4, 1e-12);
  EXPECT_EQ(s.theta_prev, 1.05);
  // w* = 200 rad/s from rest at 1.05 rad: e = 200, u = 50.4 A > 7 A: I* = 7 A, saturated, and the
  // integrator holds (the error pushes further out).
  out = VelocityLoopStep(p, T, 1.05, false, 200.0, 0.0, &s);
  EXPECT_EQ(out.omega_meas, 0.0);
  EXPECT_EQ(out.i_cmd, 7.0);
  EXPECT_TRUE(out.saturated);
  EXPECT_NEAR(s.xi, 0.4, 1e-12);
  // Current mode (torque control, the load drive): only the limit acts.
  out = VelocityLoopStep(p, T, 1.05, true, 0.0, -9.0, &s);
  EXPECT_EQ(out.i_cmd, -7.0);
  EXPECT_TRUE(out.saturated);
  out = VelocityLoopStep(p, T, 1.05, true, 0.0, 3.0, &s);
  EXPECT_EQ(out.i_cmd, 3.0);
  EXPECT_FALSE(out.saturated);
  EXPECT_NEAR(s.xi, 0.4, 1e-12);
}

TEST(PositionLoop, ProportionalWithRateFeedForwardAndBothLimits) {
  MasterParams m;  // kp 40 1/s, v_max 0.12 m/s
  const double r = 5e-4;  // m/rad
  // 40 (0.06 - 0.0595) + 0.01 = 0.03 m/s -> 60 rad/s.
  EXPECT_NEAR(PositionLoopStep(m, ControlMode::kPosition, r, 500.0, 0.06, 0.01, 0.0595), 60.0,
              1e-9);
  // 40 * 0.01 + 0.01 = 0.41 m/s -> limited to 0.12 m/s -> 240 rad/s; with r = 1e-4 the speed
  // limit 500 rad/s acts instead of 1200.
  EXPECT_NEAR(PositionLoopStep(m, ControlMode::kPosition, r, 500.0, 0.06, 0.01, 0.05), 240.0,
              1e-9);
  EXPECT_EQ(PositionLoopStep(m, ControlMode::kPosition, 1e-4, 500.0, 0.06, 0.01, 0.05), 500.0);
  // Velocity mode: the command is the ram velocity; torque mode: no speed command.
  EXPECT_NEAR(PositionLoopStep(m, ControlMode::kVelocity, r, 500.0, -0.05, 0.3, 0.0), -100.0,
              1e-9);
  EXPECT_EQ(PositionLoopStep(m, ControlMode::kTorque, r, 500.0, 0.06, 0.01, 0.0), 0.0);
}

TEST(ForceLoop, FeedForwardThroughTheTransmissionPlusPiAndSpeedDamping) {
  MasterParams m;  // kp_F 1.5e-4 A/N, ki_F 0.03 A/(N s), k_d 0.06 A s/rad, weight 1
  EmaParams load;  // J 2e-4 kg m^2, m 8 kg, tau_c 0.02 N m, w_s 0.5 rad/s, limit 7 A
  Transmission tr{5e-4, 0.855, 0.76, 1.0 / 0.855, 1.0};
  const double kt = 0.5, T = 5e-4;
  // Driving: v_ff = 0.02 m/s -> w_ff = 40 rad/s, eta = 1/0.855;
  // tau_ff = 5e-4 * 4000 / 0.855 + (2e-4 + 8 * 2.5e-7) * 0.1 / 5e-4 + 0.02 s(80)
  //        = 2.339181286... + 0.0404 + 0.02 * 80 / sqrt(6401);
  // e = 100 N: xi+ = 0.2 + 5e-4 * 0.03 * 100 = 0.2015 A;
  // I = tau_ff / 0.5 + 1.5e-4 * 100 + 0.2015 + 0.06 * (40 - 35).
  ForceLoopState s;
  s.xi = 0.2;
  ForceLoopOutput out = ForceLoopStep(m, load, tr, kt, T, 4000.0, 3900.0, 0.02, 0.1, 35.0, &s);
  const double tau_ff = 2.0 / 0.855 + 0.0404 + 0.02 * 80.0 / std::sqrt(6401.0);
  EXPECT_NEAR(out.omega_ff, 40.0, 1e-12);
  EXPECT_NEAR(s.xi, 0.2015, 1e-15);
  EXPECT_NEAR(out.i_demand, tau_ff / 0.5 + 0.015 + 0.2015 + 0.3, 1e-12);
  // Back-driven: v_ff = -0.02 m/s -> w_ff = -40 rad/s, eta = eta_b = 0.76, no acceleration:
  // tau_ff = 5e-4 * 4000 * 0.76 - 0.02 s(80); xi+ = 0.2015 + 0.0015 = 0.203 A;
  // I = tau_ff / 0.5 + 0.015 + 0.203 + 0.06 * (-40 - 35).
  out = ForceLoopStep(m, load, tr, kt, T, 4000.0, 3900.0, -0.02, 0.0, 35.0, &s);
  EXPECT_NEAR(out.i_demand,
              (1.52 - 0.02 * 80.0 / std::sqrt(6401.0)) / 0.5 + 0.015 + 0.203 - 4.5, 1e-12);
  // The integrator is bounded by the load drive's current limit.
  s.xi = 6.999;
  (void)ForceLoopStep(m, load, tr, kt, T, 1e6, 0.0, 0.0, 0.0, 0.0, &s);
  EXPECT_EQ(s.xi, load.drive.current_limit);
}

TEST(Hall, SectorCentresAndSpeedFromEdges) {
  // The centre of sector s is pi/3 (s + 1): in the sector, and its six-step commutation is the
  // sector's.
  for (int s = 0; s < 6; ++s) EXPECT_EQ(SixStepSector(HallSectorCentre(s)), s);
  // 4 pole pairs, edges 1 ms apart forwards: w = (pi/3) / (4 * 1e-3) = 261.799... rad/s.
  HallSpeedState h;
  EXPECT_EQ(HallSpeedStep(4.0, 0.0, 2, &h), 0.0);    // first sector seen
  EXPECT_EQ(HallSpeedStep(4.0, 0.5e-3, 3, &h), 0.0);  // first edge: no interval yet
  EXPECT_NEAR(HallSpeedStep(4.0, 1.5e-3, 4, &h), kPi / 3 / 4e-3, 1e-9);
  // Between edges the estimate holds until the next edge is late: at 1 ms + 2.5 ms since the
  // edge the bound is (pi/3) / (4 * 2.5e-3) = 104.7 rad/s.
  EXPECT_NEAR(HallSpeedStep(4.0, 2.0e-3, 4, &h), kPi / 3 / 4e-3, 1e-9);
  EXPECT_NEAR(HallSpeedStep(4.0, 4.0e-3, 4, &h), kPi / 3 / (4 * 2.5e-3), 1e-9);
  // Backwards (sector 4 -> 3) 0.5 ms after that: negative.
  EXPECT_NEAR(HallSpeedStep(4.0, 4.5e-3, 3, &h), -kPi / 3 / (4 * 3e-3), 1e-9);
  // A wrong edge (3 -> 5 skips a sector) gives no speed, and resets the timing.
  EXPECT_EQ(HallSpeedStep(4.0, 5.0e-3, 5, &h), 0.0);
  EXPECT_EQ(HallSpeedStep(4.0, 6.0e-3, 0, &h), 0.0);
  EXPECT_NEAR(HallSpeedStep(4.0, 7.0e-3, 1, &h), kPi / 3 / 4e-3, 1e-9);
  // Between edges the angle advances from the crossed boundary (sector 1 starts at pi/2) at
  // p w = pi/3 per ms, and stays inside the sector.
  EXPECT_NEAR(HallAngle(h, 4.0, 7.5e-3), kPi / 2 + kPi / 6, 1e-9);
  EXPECT_NEAR(HallAngle(h, 4.0, 9.0e-3), kPi / 2 + kPi / 3 - 1e-6, 1e-12);
  HallSpeedState fresh;
  EXPECT_EQ(HallAngle(fresh, 4.0, 0.0), HallSectorCentre(0));
}

TEST(SixStep, SectorsFollowTheElectricalAngle) {
  // Sector s covers [pi/6 + s pi/3, pi/6 + (s + 1) pi/3) modulo 2 pi.
  EXPECT_EQ(SixStepSector(kPi / 3), 0);
  EXPECT_EQ(SixStepSector(kPi / 2 + 1e-9), 1);
  EXPECT_EQ(SixStepSector(kPi / 6 - 1e-9), 5);  // wraps below pi/6
  EXPECT_EQ(SixStepSector(kPi / 3 + 4 * kPi), 0);
  EXPECT_EQ(SixStepSector(-kPi / 2 + 1e-9), 4);  // 3 pi/2
  // In each sector the driven pair conducts on its flat tops: the six-step commutation.
  for (int sector = 0; sector < 6; ++sector) {
    const double mid = kPi / 6 + (sector + 0.5) * kPi / 3;
    double g[3];
    CommutationValues(BackEmfShape::kTrapezoidal, mid, g);
    EXPECT_EQ(SixStepSector(mid), sector);
    EXPECT_EQ(g[kSixStepHigh[sector]], 1.0) << sector;
    EXPECT_EQ(g[kSixStepLow[sector]], -1.0) << sector;
  }
}

}  // namespace
}  // namespace emaphm::ema
