#include "emaphm/ema/stepper.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace emaphm::ema {
namespace {

constexpr double kPi = std::numbers::pi;

StepperParams NoDetent() {
  StepperParams m;
  m.detent_torque = 0.0;
  return m;
}

TEST(Stepper, StaticTorqueAngleCurveOfTheMicrostepCurrents) {
  const StepperParams m = NoDetent();
  const double amplitude = 3.0, theta_c = 0.1234;
  const PhasePair i = MicrostepCurrents(m, amplitude, theta_c);
  for (double dtheta : {-0.02, -kPi / (2 * 50), -0.004, 0.0, 0.003, kPi / (4 * 50), 0.025}) {
    const double expected = -m.torque_constant * amplitude * std::sin(m.rotor_teeth * dtheta);
    EXPECT_NEAR(StepperTorque(m, i, theta_c + dtheta), expected, 1e-12) << dtheta;
    EXPECT_NEAR(StaticTorque(m, amplitude, dtheta), expected, 1e-12);
  }
  // The restoring peak k I sits a quarter of an electrical period (one full step, 1.8 deg) off.
  EXPECT_NEAR(StepperTorque(m, i, theta_c - kPi / (2 * 50)), m.torque_constant * amplitude, 1e-12);
}

TEST(Stepper, HoldingTorqueOfTheNema34ClassAtRatedCurrent) {
  StepperParams m = NoDetent();
  EXPECT_NEAR(m.HoldingTorque(), 4.6, 0.01);
  // Both phases at rated current (full step): the largest torque over the rotor angle.
  const PhasePair i{m.rated_current, m.rated_current};
  double peak = 0.0;
  for (int k = 0; k < 20000; ++k) {
    peak = std::max(peak, std::fabs(StepperTorque(m, i, k * (2 * kPi / 50) / 20000)));
  }
  EXPECT_NEAR(peak, 4.6, 0.01);
}

TEST(Stepper, DetentTorqueHasFourPeriodsPerElectricalCycle) {
  StepperParams m;
  const PhasePair off{0.0, 0.0};
  const double quarter_tooth = 2 * kPi / 50 / 4;
  for (double theta : {0.001, 0.0042, 0.017}) {
    EXPECT_NEAR(StepperTorque(m, off, theta), StepperTorque(m, off, theta + quarter_tooth), 1e-12);
    EXPECT_NEAR(StepperTorque(m, off, theta), -m.detent_torque * std::sin(4 * 50 * theta), 1e-12);
  }
}

TEST(Stepper, BackEmfPowerEqualsTorqueTimesSpeed) {
  const StepperParams m = NoDetent();
  const PhasePair i{1.7, -2.4};
  const double theta = 0.37, omega = 21.0;
  const PhasePair e = StepperBackEmf(m, theta, omega);
  EXPECT_NEAR(e.a * i.a + e.b * i.b, StepperTorque(m, i, theta) * omega, 1e-10);
}

// RK4 of the locked phase a: L di/dt = V - R i; i(tau) = V/R (1 - 1/e).
TEST(Stepper, LockedPhaseRisesWithTheElectricalTimeConstant) {
  const StepperParams m;
  const double v = 3.0, tau = m.ElectricalTimeConstant();
  EXPECT_NEAR(tau, 5.5e-3 / 0.6, 1e-15);
  const PhasePair zero_emf = StepperBackEmf(m, 0.2, 0.0);
  const int steps = 2000;
  const double h = tau / steps;
  PhasePair i{0.0, 0.0};
  auto rate = [&](const PhasePair& x) { return StepperCurrentRates(m, {v, 0.0}, x, zero_emf); };
  for (int k = 0; k < steps; ++k) {
    const PhasePair k1 = rate(i);
    const PhasePair k2 = rate({i.a + 0.5 * h * k1.a, i.b});
    const PhasePair k3 = rate({i.a + 0.5 * h * k2.a, i.b});
    const PhasePair k4 = rate({i.a + h * k3.a, i.b});
    i.a += h / 6 * (k1.a + 2 * k2.a + 2 * k3.a + k4.a);
  }
  EXPECT_NEAR(i.a, v / m.resistance * (1.0 - std::exp(-1.0)), 1e-9);
  EXPECT_EQ(i.b, 0.0);
}

TEST(Stepper, DriveRegulatorFollowsItsReferenceWithItsBandwidthUntilTheBusSaturates) {
  const StepperParams m;
  const StepperDriveParams d;
  const PhasePair ref{2.0, -1.0}, i{1.5, -1.2};
  const PhasePair e = StepperBackEmf(m, 0.3, 10.0);
  const PhasePair v = StepperDriveVoltages(m, d, ref, i, e);
  const PhasePair di = StepperCurrentRates(m, v, i, e);
  // R i* + e + L w_c (i* - i) - R i - e = L (w_c + R/L)(i* - i): di/dt = (w_c + R/L)(i* - i).
  const double rate = d.current_bandwidth + m.resistance / m.inductance;
  EXPECT_NEAR(di.a, rate * (ref.a - i.a), 1e-9);
  EXPECT_NEAR(di.b, rate * (ref.b - i.b), 1e-9);
  // A large error saturates at the bus voltage.
  const PhasePair vs = StepperDriveVoltages(m, d, {5.0, -5.0}, {0.0, 0.0}, {0.0, 0.0});
  EXPECT_EQ(vs.a, d.bus_voltage);
  EXPECT_EQ(vs.b, -d.bus_voltage);
}

TEST(Stepper, SupplyCurrentByPowerBalance) {
  StepperDriveParams d;
  d.bus_voltage = 40.0;
  d.quiescent_power = 4.0;
  d.efficiency = 0.8;
  EXPECT_DOUBLE_EQ(StepperSupplyCurrent(d, 60.0), (4.0 + 60.0 / 0.8) / 40.0);
  EXPECT_DOUBLE_EQ(StepperSupplyCurrent(d, -10.0), 4.0 / 40.0);  // no regeneration to supply
  const StepperParams m;
  // Standing still at amplitude 4 A: copper loss R I^2 only.
  EXPECT_DOUBLE_EQ(StepperIdealTerminalPower(m, 4.0, 0.0, 0.0), 0.6 * 16.0);
}

// Rotor on a standing microstep (theta_c = 0) with viscous damping b, opposed by a load torque
// T_L ramped up over 0.2 s and then held: it settles at N_r dtheta = -asin(T_L / (k I)) while
// T_L < k I and slips (loses synchronism, runs away by more than a tooth pitch) once T_L exceeds
// the peak torque k I.
double FinalLoadAngle(double load_fraction) {
  const StepperParams m = NoDetent();
  const double amplitude = 4.0, b = 0.02;
  const double load = load_fraction * m.torque_constant * amplitude;
  const PhasePair i = MicrostepCurrents(m, amplitude, 0.0);
  double theta = 0.0, omega = 0.0;
  const double h = 1e-5;
  for (int k = 0; k < 50000; ++k) {  // 0.5 s, semi-implicit Euler
    const double applied = load * std::min(1.0, k * h / 0.2);
    omega += h * (StepperTorque(m, i, theta) - applied - b * omega) / m.rotor_inertia;
    theta += h * omega;
  }
  return theta;
}

TEST(Stepper, PullOutWhenTheLoadExceedsThePeakTorque) {
  const double tooth = 2 * kPi / 50;
  EXPECT_NEAR(FinalLoadAngle(0.5), -std::asin(0.5) / 50, 1e-6);
  EXPECT_NEAR(FinalLoadAngle(0.95), -std::asin(0.95) / 50, 1e-5);
  EXPECT_LT(FinalLoadAngle(1.05), -tooth);
}

TEST(Stepper, ParameterChecks) {
  std::string error;
  StepperParams m;
  EXPECT_TRUE(m.IsValid(&error)) << error;
  m.inductance = 0.0;
  EXPECT_FALSE(m.IsValid(&error));
  EXPECT_NE(error.find("inductance"), std::string::npos);
  StepperDriveParams d;
  EXPECT_TRUE(d.IsValid(&error)) << error;
  d.efficiency = 1.5;
  EXPECT_FALSE(d.IsValid(&error));
  EXPECT_NE(error.find("efficiency"), std::string::npos);
}

}  // namespace
}  // namespace emaphm::ema
