// Bayes' rule over failure modes on a hand-worked two-mode example, the prior-weighted accuracy
// of the raw and MAP decision rules, and bad input.
#include "emaphm/fusion/mode_posterior.h"

#include <gtest/gtest.h>

#include <cmath>

#include "emaphm/core/error.h"

namespace emaphm::fusion {
namespace {

// Modes A, B; outputs x, y. Counts A: [8, 2], B: [3, 7]; smoothing a = 1:
//   L(x|A) = 9/12 = 0.75, L(y|A) = 3/12 = 0.25, L(x|B) = 4/12 = 1/3, L(y|B) = 8/12 = 2/3.
// Rates 1 and 3 -> P(A) = 0.25, P(B) = 0.75.
//   y = x: 0.25 * 0.75 = 0.1875, 0.75 / 3 = 0.25; sum 0.4375 -> P(A|x) = 3/7, P(B|x) = 4/7.
//   y = y: 0.0625, 0.5; sum 0.5625 -> P(A|y) = 1/9, P(B|y) = 8/9.
// The MAP rule decides B for both outputs, although x alone points to A: B is three times as
// frequent in the field. Prior-weighted accuracy on the same counts:
//   raw rule (x -> A, y -> B): 0.25 * 8/10 + 0.75 * 7/10 = 0.725
//   MAP rule (x -> B, y -> B): 0.25 * 0    + 0.75 * 1    = 0.75
ConfusionTable HandTable() {
  return {{"A", "B"}, {"x", "y"}, {{8, 2}, {3, 7}}};
}

TEST(ModePosterior, BayesRuleByHand) {
  const ModePosterior p(HandTable(), {1.0, 3.0}, {.smoothing = 1.0});
  EXPECT_DOUBLE_EQ(p.prior()[0], 0.25);
  EXPECT_DOUBLE_EQ(p.Likelihood(0, 0), 0.75);
  EXPECT_DOUBLE_EQ(p.Likelihood(1, 1), 2.0 / 3.0);
  const std::vector<double> px = p.Posterior(0), py = p.Posterior(1);
  EXPECT_NEAR(px[0], 3.0 / 7.0, 1e-15);
  EXPECT_NEAR(px[1], 4.0 / 7.0, 1e-15);
  EXPECT_NEAR(py[0], 1.0 / 9.0, 1e-15);
  EXPECT_NEAR(py[1], 8.0 / 9.0, 1e-15);
  EXPECT_EQ(p.MapRule(), (std::vector<int>{1, 1}));
  EXPECT_NEAR(PriorWeightedAccuracy(HandTable(), p.prior(), {0, 1}), 0.725, 1e-15);
  EXPECT_NEAR(PriorWeightedAccuracy(HandTable(), p.prior(), p.MapRule()), 0.75, 1e-15);
  // Equal rates: the likelihood alone decides, and x -> A again.
  const ModePosterior flat(HandTable(), {2.0, 2.0}, {.smoothing = 1.0});
  EXPECT_EQ(flat.MapRule(), (std::vector<int>{0, 1}));
}

TEST(PriorWeightedAccuracy, SkipsRowsWithoutCountsAndRenormalises) {
  const ConfusionTable t{{"A", "B"}, {"x", "y"}, {{0, 0}, {1, 3}}};
  EXPECT_DOUBLE_EQ(PriorWeightedAccuracy(t, {0.9, 0.1}, {0, 1}), 0.75);
  const ConfusionTable empty{{"A"}, {"x"}, {{0}}};
  EXPECT_TRUE(std::isnan(PriorWeightedAccuracy(empty, {1.0}, {0})));
}

TEST(ModePosterior, BadInputThrows) {
  EXPECT_THROW(ModePosterior(HandTable(), {1.0}), InputError);
  EXPECT_THROW(ModePosterior(HandTable(), {0.0, 0.0}), InputError);
  EXPECT_THROW(ModePosterior(HandTable(), {-1.0, 2.0}), InputError);
  ConfusionTable bad = HandTable();
  bad.counts[1] = {1.0};
  EXPECT_THROW(ModePosterior(bad, {1.0, 1.0}), InputError);
  bad.counts[1] = {1.0, -2.0};
  EXPECT_THROW(ModePosterior(bad, {1.0, 1.0}), InputError);
  EXPECT_THROW(ModePosterior(HandTable(), {1.0, 1.0}, {.smoothing = 0.0}), InputError);
}

}  // namespace
}  // namespace emaphm::fusion
