#include "emaphm/degradation/insulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace emaphm::degradation {
namespace {

// B = ln 2 T_ref (T_ref + HIC) / HIC with T_ref = 428.15 K, HIC = 10 K:
//   428.15 x 438.15 = 187593.9225; / 10 = 18759.392; x ln 2 = 13003.02 K,
// i.e. E_a = B k_B = 13003.02 x 8.617333e-5 eV/K = 1.1205 eV (insulation systems: ~0.8-1.5 eV).
TEST(Insulation, ActivationTemperatureFromHalvingInterval) {
  const InsulationParams p;
  EXPECT_NEAR(ActivationTemperature(p), 13003.02, 0.01);
  EXPECT_NEAR(ActivationTemperature(p) * 8.617333e-5, 1.1205, 1e-4);
}

// AF(T_ref) = 1 and AF(T_ref + HIC) = 2 by construction. Below T_ref Arrhenius is not the plain
// 2^(dT/10) rule: AF(418.15) = exp(-B 10 / (428.15 x 418.15)) = exp(-130029.9 / 179030.9)
// = exp(-0.726302) = 0.48371 (the 10 K rule would give 0.5).
TEST(Insulation, AccelerationFactorIsArrhenius) {
  const InsulationParams p;
  EXPECT_NEAR(ThermalAcceleration(p, 428.15), 1.0, 1e-14);
  EXPECT_NEAR(ThermalAcceleration(p, 438.15), 2.0, 1e-12);
  EXPECT_NEAR(ThermalAcceleration(p, 418.15), 0.48371, 2e-5);
  // 85 degC: exp(B (1/358.15 - 1/428.15)) = exp(13003.02 x 70 / 153342.9) = exp(5.93574) = 378.36
  // longer than at 155 degC: L = 20000 h x 378.36 = 7.567e6 h.
  EXPECT_NEAR(InsulationLife(p, 358.15) / 3600.0 / 7.567e6, 1.0, 2e-4);
  // The life halves about every 10 K near T_ref, and the ratio drifts away from it:
  // L(T) / L(T + 10) = exp(10 B / (T (T + 10))) = 2.1423 at 408.15 K, 2.0674 at 418.15 K,
  // 1.9391 at 438.15 K, 1.8838 at 448.15 K.
  const double t[4] = {408.15, 418.15, 438.15, 448.15};
  const double ratio[4] = {2.1423, 2.0674, 1.9391, 1.8838};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(InsulationLife(p, t[i]) / InsulationLife(p, t[i] + 10.0), ratio[i], 1e-4) << t[i];
  }
}

// Constant AF = 4, m_L = 1.25, m_g = 0.8, L_ref = 1000 s, r_ref = 0.01 /s, s_0 = 0.02:
//   dD/dt = 1.25 x 4 / 1000 = 5e-3 /s -> initiation at t_i = 1 / 5e-3 = 200 s;
//   s(t) = 0.02 exp(0.8 x 0.01 x 4 (t - 200)) = 0.02 exp(0.032 (t - 200)).
// At t = 250 s: s = 0.02 e^1.6 = 0.099061; time to s = 0.3: 200 + ln(15) / 0.032 = 284.626 s.
InsulationParams Fast() {
  InsulationParams p;
  p.reference_life = 1000.0;
  p.growth_rate = 0.01;
  return p;
}

TEST(Insulation, ExactStepMatchesClosedForm) {
  const InsulationParams p = Fast();
  InsulationState one;
  AdvanceInsulation(p, 4.0, 250.0, 1.25, 0.8, &one);
  EXPECT_NEAR(one.consumed_life, 1.25, 1e-12);
  EXPECT_NEAR(one.shorted_fraction, 0.02 * std::exp(1.6), 1e-12);
  EXPECT_NEAR(one.shorted_fraction, 0.099061, 1e-6);
  // Many small steps (initiation inside one of them) give the same state.
  InsulationState many;
  for (int i = 0; i < 1000; ++i) AdvanceInsulation(p, 4.0, 0.25, 1.25, 0.8, &many);
  EXPECT_NEAR(many.shorted_fraction, one.shorted_fraction, 1e-12);
  EXPECT_NEAR(many.consumed_life, one.consumed_life, 1e-12);
  // Before initiation nothing is shorted.
  InsulationState early;
  AdvanceInsulation(p, 4.0, 199.0, 1.25, 0.8, &early);
  EXPECT_EQ(early.shorted_fraction, 0.0);
  EXPECT_NEAR(early.consumed_life, 0.995, 1e-12);
}

TEST(Insulation, OdeFormAgreesWithExactStep) {
  // RK4 on the derivatives from just after initiation (s = s_0, D = 1) over 50 s.
  const InsulationParams p = Fast();
  InsulationState x{1.0, p.initial_short_fraction};
  const double h = 0.05;
  for (int i = 0; i < 1000; ++i) {
    auto f = [&](const InsulationState& y) { return InsulationDerivatives(p, y, 4.0, 1.25, 0.8); };
    const auto k1 = f(x);
    const auto k2 = f({x.consumed_life + 0.5 * h * k1.consumed_life,
                       x.shorted_fraction + 0.5 * h * k1.shorted_fraction});
    const auto k3 = f({x.consumed_life + 0.5 * h * k2.consumed_life,
                       x.shorted_fraction + 0.5 * h * k2.shorted_fraction});
    const auto k4 =
        f({x.consumed_life + h * k3.consumed_life, x.shorted_fraction + h * k3.shorted_fraction});
    x.consumed_life +=
        h / 6 * (k1.consumed_life + 2 * k2.consumed_life + 2 * k3.consumed_life + k4.consumed_life);
    x.shorted_fraction += h / 6 *
                          (k1.shorted_fraction + 2 * k2.shorted_fraction + 2 * k3.shorted_fraction +
                           k4.shorted_fraction);
  }
  EXPECT_NEAR(x.shorted_fraction, 0.099061, 1e-6);
  EXPECT_NEAR(x.consumed_life, 1.25, 1e-12);
}

TEST(Insulation, TimeToShortIsTheInverseOfTheStep) {
  const InsulationParams p = Fast();
  const InsulationState fresh;
  const double t = InsulationTimeToShort(p, fresh, 4.0, 1.25, 0.8, 0.3);
  EXPECT_NEAR(t, 200.0 + std::log(15.0) / 0.032, 1e-9);
  EXPECT_NEAR(t, 284.626, 1e-3);
  InsulationState x;
  AdvanceInsulation(p, 4.0, t, 1.25, 0.8, &x);
  EXPECT_NEAR(x.shorted_fraction, 0.3, 1e-12);
  EXPECT_EQ(InsulationTimeToShort(p, x, 4.0, 1.25, 0.8, 0.2), 0.0);
  EXPECT_TRUE(std::isinf(InsulationTimeToShort(p, fresh, 0.0, 1.0, 1.0, 0.3)));
  EXPECT_TRUE(std::isinf(InsulationTimeToShort(p, fresh, 4.0, 1.0, 1.0, 1.5)));
}

TEST(Insulation, ShortedFractionSaturatesAtOne) {
  const InsulationParams p = Fast();
  InsulationState x;
  AdvanceInsulation(p, 4.0, 1e6, 1.0, 1.0, &x);
  EXPECT_EQ(x.shorted_fraction, 1.0);
  EXPECT_EQ(InsulationDerivatives(p, x, 4.0, 1.0, 1.0).shorted_fraction, 0.0);
}

TEST(Insulation, MinerSumOverTemperatureHistory) {
  // 100 s at T_ref + 10 K (AF 2) then 100 s at T_ref (AF 1) with L_ref = 1000 s:
  // D = (200 + 100) / 1000 = 0.3, whatever the order.
  const InsulationParams p = Fast();
  InsulationState a, b;
  AdvanceInsulation(p, ThermalAcceleration(p, 438.15), 100.0, 1.0, 1.0, &a);
  AdvanceInsulation(p, ThermalAcceleration(p, 428.15), 100.0, 1.0, 1.0, &a);
  AdvanceInsulation(p, ThermalAcceleration(p, 428.15), 100.0, 1.0, 1.0, &b);
  AdvanceInsulation(p, ThermalAcceleration(p, 438.15), 100.0, 1.0, 1.0, &b);
  EXPECT_NEAR(a.consumed_life, 0.3, 1e-12);
  EXPECT_NEAR(b.consumed_life, 0.3, 1e-12);
}

TEST(Insulation, Validation) {
  std::string err;
  EXPECT_TRUE(InsulationParams{}.IsValid(&err)) << err;
  InsulationParams p;
  p.halving_interval = 0.0;
  EXPECT_FALSE(p.IsValid(&err));
  EXPECT_NE(err.find("halving_interval"), std::string::npos);
  p = {};
  p.initial_short_fraction = 1.0;
  EXPECT_FALSE(p.IsValid(&err));
  p = {};
  p.reference_life = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(p.IsValid(&err));
}

}  // namespace
}  // namespace emaphm::degradation
