#include "emaphm/prognostics/health_indicator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "emaphm/core/error.h"
#include "emaphm/core/random.h"

namespace emaphm::prognostics {
namespace {

// One informative feature x = s (and a constant one, dropped): z = (s - mean) / sd, Z^T Z = n,
// Z^T (s - mean) = n sd, so w = n sd / (n + lambda n) = sd / (1 + lambda) and
// HI = mean + (s - mean) / (1 + lambda). Stages 0..3: mean 1.5; lambda = 1 gives
// HI(3) = 1.5 + 1.5 / 2 = 2.25 and HI(0) = 0.75; lambda = 0 reproduces the stage.
TEST(HealthIndicator, RidgeShrinksTowardsTheMeanStage) {
  const std::vector<std::vector<double>> x = {{0, 7}, {1, 7}, {2, 7}, {3, 7}};
  const std::vector<double> s = {0, 1, 2, 3};
  HealthIndicatorOptions o;
  o.ridge = 1.0;
  const HealthIndicator h = FitHealthIndicator(x, s, o);
  ASSERT_EQ(h.used.size(), 1u);
  EXPECT_EQ(h.used[0], 0);
  EXPECT_NEAR(h.Evaluate(std::vector<double>{3, 7}), 2.25, 1e-12);
  EXPECT_NEAR(h.Evaluate(std::vector<double>{0, 7}), 0.75, 1e-12);
  o.ridge = 0.0;
  const HealthIndicator exact = FitHealthIndicator(x, s, o);
  EXPECT_NEAR(exact.Evaluate(std::vector<double>{2, -100}), 2.0, 1e-12);
}

// Two runs of a noisy linear progression: cross-validation over the runs picks a small ridge
// (the signal is strong), and the indicator is monotonic on a third run it never saw.
TEST(HealthIndicator, CrossValidatedFitTracksUnseenRuns) {
  RandomStream rng(4, "hi");
  std::vector<std::vector<double>> x;
  std::vector<double> s;
  std::vector<int> run;
  auto row = [&](double stage) {
    return std::vector<double>{2.0 * stage + 0.3 * rng.Normal(), rng.Normal(),
                               -stage + 0.5 * rng.Normal()};
  };
  for (int r = 1; r <= 2; ++r) {
    for (int stage = 0; stage <= 8; ++stage) {
      for (int k = 0; k < 5; ++k) {
        x.push_back(row(stage));
        s.push_back(stage);
        run.push_back(r);
      }
    }
  }
  double chosen = 0.0;
  const std::vector<double> ridges = {0.001, 1.0, 100.0};
  const HealthIndicator h = FitHealthIndicatorCrossValidated(x, s, run, ridges, &chosen);
  EXPECT_LT(chosen, 100.0);
  std::vector<double> stage, hi;
  for (int st = 0; st <= 8; ++st) {
    for (int k = 0; k < 5; ++k) {
      stage.push_back(st);
      hi.push_back(h.Evaluate(row(st)));
    }
  }
  const MonotonicityReport m = Monotonicity(stage, hi);
  EXPECT_EQ(m.cycles, 45);
  EXPECT_GT(m.rho_cycles, 0.95);
  EXPECT_DOUBLE_EQ(m.rho_stage_medians, 1.0);
  ASSERT_EQ(m.stages.size(), 9u);
}

TEST(HealthIndicator, BadInput) {
  EXPECT_THROW((void)FitHealthIndicator({{1.0}}, std::vector<double>{1.0}), InputError);
  EXPECT_THROW((void)FitHealthIndicator({{1.0, 2.0}, {1.0}}, std::vector<double>{1.0, 2.0}),
               InputError);
  EXPECT_THROW((void)FitHealthIndicator({{1.0}, {NAN}}, std::vector<double>{1.0, 2.0}), InputError);
}

}  // namespace
}  // namespace emaphm::prognostics
