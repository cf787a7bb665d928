#include "emaphm/twin/drift.h"

#include <gtest/gtest.h>

#include "emaphm/core/error.h"
#include "emaphm/twin/rig_sim.h"

namespace emaphm::twin {
namespace {

TEST(Drift, LinearTrendByHand) {
  // x 1..4, y 1.0 1.2 1.3 1.7: S_xx = 5, S_xy = 1.1, slope 0.22; residuals 0.03 0.01 -0.11 0.07,
  // SSR = 0.018, se = sqrt(0.018 / 2 / 5) = 0.0424264.
  const LinearTrend t = FitLinearTrend({1, 2, 3, 4}, {1.0, 1.2, 1.3, 1.7});
  EXPECT_NEAR(t.x_mean, 2.5, 1e-15);
  EXPECT_NEAR(t.mean, 1.3, 1e-15);
  EXPECT_NEAR(t.slope, 0.22, 1e-14);
  EXPECT_NEAR(t.slope_se, 0.0424264, 1e-7);
  EXPECT_NEAR(t.At(5.0), 1.3 + 0.22 * 2.5, 1e-14);
}

// Twin cycles whose Coulomb friction grows by 50 N per run: by the supply's power balance the
// steady current grows by dF v / (eta_d V) = 50 x 0.024 / (eta_d V) per run in both movements,
// and the trend fitted on runs 1-4 predicts run 5.
TEST(Drift, FrictionTrendSeenInTheSteadyCurrent) {
  const RigParams base = LoadRigParams(EMAPHM_SOURCE_DIR "/examples/twin/cranfield-rig-tuned.yaml");
  std::vector<validation::RigCycle> cycles;
  for (int run = 1; run <= 5; ++run) {
    RigParams p = base;
    p.friction.coulomb_extend += 50.0 * run;
    p.friction.coulomb_retract += 50.0 * run;
    SimulatedCycle s = SimulateRigCycle(p, {.load = 196.1, .noise = false, .run = run});
    cycles.push_back(std::move(s.cycle));
  }
  const double per_run = 50.0 * 0.024 / (base.drive.efficiency * base.drive.bus_voltage);
  const auto drift = EstimateRunDrift(cycles, {1, 2, 3, 4}, {5});
  ASSERT_EQ(drift.size(), 2u);
  for (const auto& d : drift) {
    EXPECT_NEAR(d.trend.slope, per_run, 0.05 * per_run) << d.feature;
    EXPECT_NEAR(d.test_rms_about_mean, 2.5 * d.trend.slope, 0.1 * per_run) << d.feature;
    EXPECT_LT(d.test_rms_about_trend, 0.1 * per_run) << d.feature;
  }
  EXPECT_THROW((void)EstimateRunDrift(cycles, {1}, {5}), InputError);
}

}  // namespace
}  // namespace emaphm::twin
