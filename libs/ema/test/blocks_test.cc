// Each block against its governing equation (docs/model.md): make inputs, evaluate, compare.
#include <gtest/gtest.h>

#include <cmath>

#include "emaphm/ema/blocks.h"

namespace emaphm::ema {
namespace {

constexpr double kPi = 3.141592653589793;

TEST(BackEmf, TrapezoidHasFlatTopsAndLinearFlanks) {
  const auto T = BackEmfShape::kTrapezoidal;
  EXPECT_DOUBLE_EQ(BackEmfShapeValue(T, kPi / 2), 1.0);
  EXPECT_DOUBLE_EQ(BackEmfShapeValue(T, 3 * kPi / 2), -1.0);
  EXPECT_NEAR(BackEmfShapeValue(T, 0.0), 0.0, 1e-15);
  EXPECT_NEAR(BackEmfShapeValue(T, kPi / 12), 0.5, 1e-12);           // halfway up the flank
  EXPECT_NEAR(BackEmfShapeValue(T, kPi), 0.0, 1e-12);
  EXPECT_NEAR(BackEmfShapeValue(T, -kPi / 2 + 4 * kPi), -1.0, 1e-12);  // wraps
  EXPECT_NEAR(BackEmfShapeValue(BackEmfShape::kSinusoidal, 0.7), std::sin(0.7), 1e-15);
  double f[3];
  BackEmfShapes(BackEmfShape::kSinusoidal, 0.7, f);
  EXPECT_NEAR(f[1], std::sin(0.7 - 2 * kPi / 3), 1e-12);
  EXPECT_NEAR(f[2], std::sin(0.7 - 4 * kPi / 3), 1e-12);
}

TEST(Commutation, SixStepDrivesTheFlatPhases) {
  for (int i = 0; i < 720; ++i) {
    const double th = -3.0 + i * 0.0217;
    double g[3], f[3];
    CommutationValues(BackEmfShape::kTrapezoidal, th, g);
    BackEmfShapes(BackEmfShape::kTrapezoidal, th, f);
    int pos = 0, neg = 0, off = 0;
    for (int k = 0; k < 3; ++k) {
      pos += g[k] > 0.5;
      neg += g[k] < -0.5;
      off += g[k] == 0.0;
      if (g[k] != 0.0) {
        EXPECT_NEAR(f[k], g[k], 1e-9) << th;  // conducts only on a flat top
      }
    }
    EXPECT_EQ(pos, 1);
    EXPECT_EQ(neg, 1);
    EXPECT_EQ(off, 1);
  }
  EXPECT_DOUBLE_EQ(TorqueConstant(BackEmfShape::kTrapezoidal, 0.25), 0.5);
  EXPECT_DOUBLE_EQ(TorqueConstant(BackEmfShape::kSinusoidal, 0.25), 0.375);
}

TEST(PhaseConstants, TurnsFractionScalesRLinearlyLQuadraticallyKeLinearly) {
  MotorParams m;
  m.phase_b.turns_fraction = 0.5;
  m.flux_fraction = 0.8;
  PhaseConstants c;
  const double t = m.reference_temperature + 50.0;
  ComputePhaseConstants(m, t, &c);
  const double thermal = 1.0 + m.temperature_coefficient * 50.0;
  EXPECT_DOUBLE_EQ(c.r[0], m.resistance * thermal);
  EXPECT_DOUBLE_EQ(c.r[1], 0.5 * m.resistance * thermal);
  EXPECT_DOUBLE_EQ(c.l[1], 0.25 * m.inductance);
  EXPECT_DOUBLE_EQ(c.ke[1], 0.5 * 0.8 * m.ke);
  EXPECT_DOUBLE_EQ(c.ke[2], 0.8 * m.ke);
}

TEST(MotorElectrical, StarCircuitEquationsHold) {
  MotorParams m;
  m.phase_a.turns_fraction = 0.7;  // unbalanced, so the star point moves
  PhaseConstants c;
  ComputePhaseConstants(m, 320.0, &c);
  const double v[3] = {80.0, -45.0, 12.0};
  const double i[3] = {2.0, -3.5, 1.5};
  const double omega = 150.0;
  double f[3];
  BackEmfShapes(BackEmfShape::kTrapezoidal, 4.0 * 0.3, f);
  MotorElectricalOutput out;
  MotorElectrical(c, v, i, omega, f, &out);
  EXPECT_NEAR(out.di[0] + out.di[1] + out.di[2], 0.0, 1e-9);  // no neutral wire
  double torque = 0.0, pcu = 0.0, pin = 0.0, pemf = 0.0, pmag = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double e = c.ke[k] * omega * f[k];
    // v_k - v_n = R i + L di/dt + e
    EXPECT_NEAR(v[k] - out.v_neutral, c.r[k] * i[k] + c.l[k] * out.di[k] + e, 1e-9);
    torque += c.ke[k] * f[k] * i[k];
    pcu += c.r[k] * i[k] * i[k];
    pin += v[k] * i[k];
    pemf += e * i[k];
    pmag += c.l[k] * i[k] * out.di[k];
  }
  EXPECT_NEAR(out.torque, torque, 1e-12);
  EXPECT_NEAR(out.p_copper, pcu, 1e-12);
  // Power: terminals = copper + magnetic storage rate + electromechanical (torque * omega).
  EXPECT_NEAR(out.p_input, pcu + pmag + pemf, 1e-9);
  EXPECT_NEAR(pemf, out.torque * omega, 1e-9);
}

TEST(CurrentClamp, APhaseBeyondTheLimitReturnsToItAndTheOthersAreUntouched) {
  // Phase A short of turns (n = 0.4: L_a = 0.16 mH) at i = (8.2, -5, -3.2) A against I_ph = 8 A,
  // with a voltage that would grow it: after the clamp, MotorElectrical gives
  // di_a/dt = -(8.2 - 8) / tau = -4000 A/s (voltage v_a = R_a i_a + e_a
  // + (d_b / L_b + d_c / L_c) / b + r (a + b) / (a b), a = 1/L_a, b = 1/L_b + 1/L_c, d_j the
  // drives v_j - R_j i_j - e_j), phases b and c keep their voltages, and the star constraint
  // sum di = 0 still holds.
  MotorParams m;
  m.phase_a.turns_fraction = 0.4;
  PhaseConstants c;
  ComputePhaseConstants(m, m.reference_temperature, &c);
  const double i[3] = {8.2, -5.0, -3.2};
  const double f[3] = {1.0, -1.0, 0.0};
  const double omega = 100.0;
  double v[3] = {120.0, -100.0, -20.0};
  MotorElectricalOutput before;
  MotorElectrical(c, v, i, omega, f, &before);
  ASSERT_GT(before.di[0], 0.0);
  const double d_b = v[1] - c.r[1] * i[1] - c.ke[1] * omega * f[1];
  const double d_c = v[2] - c.r[2] * i[2] - c.ke[2] * omega * f[2];
  const double a = 1.0 / c.l[0], b = 1.0 / c.l[1] + 1.0 / c.l[2];
  const double rate = -0.2 / kClampTimeConstant;
  ASSERT_NEAR(rate, -4000.0, 1e-9);
  const double expected = c.r[0] * i[0] + c.ke[0] * omega * f[0] +
                          (d_b / c.l[1] + d_c / c.l[2]) / b + rate * (a + b) / (a * b);
  EXPECT_TRUE(ClampPhaseVoltages(c, 1.0, i, omega, f, 8.0, 135.0, v));
  EXPECT_NEAR(v[0], expected, 1e-12);
  EXPECT_EQ(v[1], -100.0);
  EXPECT_EQ(v[2], -20.0);
  MotorElectricalOutput after;
  MotorElectrical(c, v, i, omega, f, &after);
  EXPECT_NEAR(after.di[0], rate, 1e-9 * std::fabs(before.di[0]));
  EXPECT_NEAR(after.di[0] + after.di[1] + after.di[2], 0.0, 1e-6);
  // A current already falling faster than that, or inside the limit, is left alone.
  double falling[3] = {-120.0, 100.0, 20.0};
  EXPECT_FALSE(ClampPhaseVoltages(c, 1.0, i, omega, f, 8.0, 135.0, falling));
  EXPECT_EQ(falling[0], -120.0);
  double inside[3] = {120.0, -100.0, -20.0};
  EXPECT_FALSE(ClampPhaseVoltages(c, 1.0, i, omega, f, 9.0, 135.0, inside));
  // The rail bounds the held voltage (here the hold would need more than +-1 V).
  double railed[3] = {120.0, -100.0, -20.0};
  EXPECT_TRUE(ClampPhaseVoltages(c, 1.0, i, omega, f, 8.0, 1.0, railed));
  EXPECT_EQ(std::fabs(railed[0]), 1.0);
}

TEST(Bearing, CoulombPlusViscousSmoothAndOdd) {
  BearingParams b;
  b.friction = 0.1;
  const double cap = 3.5;
  const double fast = BearingTorque(b, cap, 200.0);
  const double u = 200.0 / b.smoothing_speed;
  EXPECT_NEAR(fast, (b.coulomb + 0.1 * cap) * u / std::sqrt(1 + u * u) + b.viscous * 200.0, 1e-12);
  EXPECT_NEAR(fast, b.coulomb + 0.35 + b.viscous * 200.0, 1e-5);
  EXPECT_DOUBLE_EQ(BearingTorque(b, cap, -7.0), -BearingTorque(b, cap, 7.0));
  EXPECT_DOUBLE_EQ(BearingTorque(b, cap, 0.0), 0.0);
}

TEST(Transmission, ForwardAndBackDrivingForceTorque) {
  GearboxParams g;
  ScrewParams s;
  const Transmission t = MakeTransmission(g, s, true);
  EXPECT_DOUBLE_EQ(t.r, 5e-3 / (2 * kPi * 3.0));
  EXPECT_DOUBLE_EQ(t.eta_f, 0.95 * 0.90);
  EXPECT_DOUBLE_EQ(t.eta_b, 0.95 * 0.80);
  const double force = 5000.0;
  // Driving: motor extends against the load (F > 0, omega > 0): tau = r F / eta_f. At 132 W
  // the smooth switch (P_s = 1 W) is within 1 / (2 (P/P_s)^2) ~ 3e-5 of its limit.
  EXPECT_NEAR(TransmissionMotorTorque(t, force, 100.0),
              t.r * force / t.eta_f, 1e-4 * t.r * force);
  // Back-driving: the load pushes the ram in (omega < 0): tau = r F eta_b.
  EXPECT_NEAR(TransmissionMotorTorque(t, force, -100.0),
              t.r * force * t.eta_b, 1e-4 * t.r * force);
  // The loss r F omega (k - 1) is never negative away from zero power.
  for (double w : {-50.0, 50.0}) {
    for (double f : {-3000.0, 3000.0}) {
      const double tau = TransmissionMotorTorque(t, f, w);
      EXPECT_GE(tau * w - t.r * f * w, 0.0);
    }
  }
  // Without gearbox: direct drive.
  EXPECT_DOUBLE_EQ(MakeTransmission(g, s, false).r, 5e-3 / (2 * kPi));
}

TEST(Drivetrain, BacklashDeadZoneAndStiffness) {
  ScrewParams s;
  s.backlash = 1e-3;
  EXPECT_EQ(DrivetrainForce(s, 0.4e-3, 1.0), 0.0);
  EXPECT_NEAR(DrivetrainForce(s, 0.6e-3, 0.01), s.stiffness * 0.1e-3 + s.damping * 0.01, 1e-6);
  EXPECT_NEAR(DrivetrainForce(s, -0.7e-3, 0.0), -s.stiffness * 0.2e-3, 1e-6);
  EXPECT_NEAR(DrivetrainEnergy(s, 0.7e-3), 0.5 * s.stiffness * 0.2e-3 * 0.2e-3, 1e-9);
}

TEST(EndStop, PenaltyContactOnlyPushes) {
  RamParams r;
  EXPECT_EQ(EndStopForce(r, 0.05, 1.0), 0.0);
  EXPECT_NEAR(EndStopForce(r, r.stroke_max + 1e-5, 0.01),
              r.end_stop_stiffness * 1e-5 + r.end_stop_damping * 0.01, 1e-6);
  EXPECT_EQ(EndStopForce(r, r.stroke_max + 1e-6, -1.0), 0.0);  // leaving: never pulls
  EXPECT_NEAR(EndStopForce(r, r.stroke_min - 2e-5, 0.0), -r.end_stop_stiffness * 2e-5, 1e-6);
}

// Analytic steady state of the nodal network: P = (Tw - Ts) / R_ws = hA (Ts - Ta) +
// eps sigma A (Ts^4 - Ta^4). Solve the surface balance by Newton, then Tw = Ts + P R_ws.
double SurfaceSteadyState(const ThermalParams& p, double power, double ta) {
  double ts = ta + 10.0;
  for (int it = 0; it < 50; ++it) {
    const double g = p.convection * p.area * (ts - ta) +
                     p.emissivity * 5.670374419e-8 * p.area * (std::pow(ts, 4) - std::pow(ta, 4)) -
                     power;
    const double dg = p.convection * p.area + 4.0 * p.emissivity * 5.670374419e-8 * p.area * ts * ts * ts;
    ts -= g / dg;
  }
  return ts;
}

TEST(Thermal, DerivativesAndSteadyStateMatchTheNodalSolution) {
  ThermalParams p;
  const double ta = 293.15, power = 40.0;
  double dw = 0, ds = 0;
  ThermalDerivatives(p, power, 350.0, 320.0, ta, &dw, &ds);
  const double q = (350.0 - 320.0) / p.winding_to_surface;
  EXPECT_NEAR(dw, (power - q) / p.winding_capacitance, 1e-12);
  const double out = p.convection * p.area * (320.0 - ta) +
                     p.emissivity * 5.670374419e-8 * p.area * (std::pow(320.0, 4) - std::pow(ta, 4));
  EXPECT_NEAR(ds, (q - out) / p.surface_capacitance, 1e-12);
  // Integrate the network (RK4, 1 s steps, 12 h) and compare with the analytic steady state.
  const double ts_ss = SurfaceSteadyState(p, power, ta);
  const double tw_ss = ts_ss + power * p.winding_to_surface;
  double tw = ta, ts = ta;
  const double h = 1.0;
  for (int n = 0; n < 12 * 3600; ++n) {
    double k1w, k1s, k2w, k2s, k3w, k3s, k4w, k4s;
    ThermalDerivatives(p, power, tw, ts, ta, &k1w, &k1s);
    ThermalDerivatives(p, power, tw + 0.5 * h * k1w, ts + 0.5 * h * k1s, ta, &k2w, &k2s);
    ThermalDerivatives(p, power, tw + 0.5 * h * k2w, ts + 0.5 * h * k2s, ta, &k3w, &k3s);
    ThermalDerivatives(p, power, tw + h * k3w, ts + h * k3s, ta, &k4w, &k4s);
    tw += h / 6 * (k1w + 2 * k2w + 2 * k3w + k4w);
    ts += h / 6 * (k1s + 2 * k2s + 2 * k3s + k4s);
  }
  EXPECT_NEAR(ts, ts_ss, 1e-6);
  EXPECT_NEAR(tw, tw_ss, 1e-6);
  EXPECT_GT(ts_ss, ta + 20.0);  // a real rise, not a trivial solution
}

TEST(Sensor, QuantizesToResolution) {
  EXPECT_DOUBLE_EQ(Quantize(0.123456, 1e-3), 0.123);
  EXPECT_DOUBLE_EQ(Quantize(-0.0126, 0.005), -0.015);
  EXPECT_DOUBLE_EQ(Quantize(0.3, 0.0), 0.3);
}

}  // namespace
}  // namespace emaphm::ema
