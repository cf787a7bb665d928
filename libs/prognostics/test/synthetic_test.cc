#include "emaphm/prognostics/synthetic.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace emaphm::prognostics {
namespace {

namespace dg = emaphm::degradation;

// Screw wear at 100 W with feedback: life 2.333e7 / m ... of order 1e8 s at the defaults; an
// accelerated coefficient (x 1000) brings the life to about a day.
dg::ProgressionModel FastScrew() {
  dg::ProgressionModel m = dg::DefaultProgression(dg::Mechanism::kScrewWear);
  m.wear.wear_coefficient = 1e-5;
  return m;
}

dg::Usage Mix() {
  dg::Usage u;
  u.segments = {{"heavy", 0.25, {330.0, 4000.0, 0.06}}, {"light", 0.75, {310.0, 1000.0, 0.04}}};
  u.mission_duration = 600.0;
  return u;
}

TEST(Synthetic, SingleSegmentEndOfLifeIsTheClosedForm) {
  const dg::ProgressionModel m = FastScrew();
  dg::Usage u;
  u.segments = {{"only", 1.0, {320.0, 2000.0, 0.05}}};
  SyntheticOptions o;
  o.measurement_sigma = 2e-6;
  const SyntheticTrajectory tr = GenerateTrajectory(m, u, o, 100e-6, 7);
  const double expected = dg::TimeToSeverity(m, dg::StressAt(m, u.segments[0].point),
                                             dg::ProgressionState{}, tr.multipliers, 100e-6);
  EXPECT_NEAR(tr.end_of_life / expected, 1.0, 1e-9);
  ASSERT_FALSE(tr.series.time.empty());
  EXPECT_LT(tr.series.time.back(), tr.end_of_life);
  EXPECT_GT(tr.series.time.back() + o.measurement_interval, tr.end_of_life);
  // Measurement noise is N(0, sigma^2): sd of the normalised residual near 1.
  double s2 = 0.0;
  for (std::size_t k = 0; k < tr.series.time.size(); ++k) {
    const double z = (tr.series.value[k] - tr.true_severity[k]) / o.measurement_sigma;
    s2 += z * z;
  }
  const double n = static_cast<double>(tr.series.time.size());
  EXPECT_NEAR(std::sqrt(s2 / n), 1.0, 5.0 / std::sqrt(2.0 * n));
  // The same seed replays the same unit; another seed draws another multiplier.
  EXPECT_EQ(GenerateTrajectory(m, u, o, 100e-6, 7).end_of_life, tr.end_of_life);
  EXPECT_NE(GenerateTrajectory(m, u, o, 100e-6, 8).multipliers[0], tr.multipliers[0]);
}

TEST(Synthetic, MissionMixAveragesToTheMeanStress) {
  // The measured interval stress averages to the mix's mean: 0.25 x 240 + 0.75 x 40 = 90 W.
  const dg::ProgressionModel m = FastScrew();
  SyntheticOptions o;
  o.measurement_sigma = 2e-6;
  dg::Usage u = Mix();
  u.mission_duration = 300.0;
  const SyntheticTrajectory tr = GenerateTrajectory(m, u, o, 100e-6, 3);
  double sum = 0.0;
  for (const auto& s : tr.series.stress) sum += s.ram_power;
  const double mean = sum / static_cast<double>(tr.series.stress.size());
  // ~2 missions per interval; missions are Bernoulli(0.25) x 200 W + 40 W: sd per mission
  // 86.6 W, so the mean of N missions has sd 86.6 / sqrt(N).
  const double missions = tr.series.time.back() / u.mission_duration;
  EXPECT_NEAR(mean, 90.0, 5.0 * 86.6 / std::sqrt(missions));
}

// The prognoser's future-use model against the mission process itself: with no unit scatter
// (m = 1) the prior RUL distribution (inverse Gaussian first passage of the cumulative stress)
// matches the spread of the end of life of 400 synthetic units that differ only in their
// missions. Mean stress mu = 0.25 x 240 + 0.75 x 40 = 90 W, sigma_s = 86.6 W, tau = 600 s.
TEST(Synthetic, FutureUseUncertaintyMatchesTheMissionProcess) {
  dg::ProgressionModel m = FastScrew();
  m.wear.coefficient_scatter = 0.0;
  PrognoserOptions po;
  po.particles = 2000;
  po.prediction_samples = 4000;
  po.end_of_life_severity = 100e-6;
  const PrognoserModel model = MakePrognoserModel(m, Mix(), po);
  EXPECT_DOUBLE_EQ(model.stress_mean, 90.0);
  EXPECT_NEAR(model.stress_variance_rate, 600.0 * 0.25 * 0.75 * 200.0 * 200.0, 1e-6);
  PrognoserData data(model);
  Initialize(model, &data, 0.0);
  RulPrediction prior;
  Predict(model, &data, &prior);
  SyntheticOptions o;
  o.measurement_sigma = 2e-6;
  o.measurement_interval = 600.0;
  std::vector<double> eol;
  for (uint64_t seed = 1; seed <= 400; ++seed) {
    eol.push_back(GenerateTrajectory(m, Mix(), o, 100e-6, seed).end_of_life);
  }
  std::sort(eol.begin(), eol.end());
  RulPrediction empirical;
  QuantilesOfSorted(eol, &empirical.quantiles);
  // Quantile standard errors of 400 draws: ~2.5 % at the median, ~4 % at 10 % / 90 %.
  EXPECT_NEAR(prior.Median() / empirical.Median(), 1.0, 0.06);
  EXPECT_NEAR(prior.Quantile(0.1) / empirical.Quantile(0.1), 1.0, 0.08);
  EXPECT_NEAR(prior.Quantile(0.9) / empirical.Quantile(0.9), 1.0, 0.08);
  // And the spread is real: the 10-90 % range is more than 20 % of the median (0.27).
  EXPECT_GT((empirical.Quantile(0.9) - empirical.Quantile(0.1)) / empirical.Median(), 0.2);
}

EvaluationOptions SmallEvaluation(int runs, int threads) {
  EvaluationOptions o;
  o.runs = runs;
  o.threads = threads;
  o.synthetic.measurement_sigma = 2e-6;
  o.synthetic.measurement_interval = 600.0;
  o.tracking.prediction_interval = 3600.0;
  return o;
}

PrognoserModel ScrewPrognoser() {
  PrognoserOptions po;
  po.particles = 300;
  po.prediction_samples = 300;
  po.end_of_life_severity = 100e-6;
  return MakePrognoserModel(FastScrew(), Mix(), po);
}

TEST(Synthetic, EvaluationIsTheSameWhateverTheThreadCount) {
  const PrognoserModel model = ScrewPrognoser();
  const EvaluationSummary one = EvaluateSynthetic(model, Mix(), SmallEvaluation(6, 1));
  const EvaluationSummary three = EvaluateSynthetic(model, Mix(), SmallEvaluation(6, 3));
  ASSERT_EQ(one.per_run.size(), 6u);
  EXPECT_EQ(one.evaluated, 6);
  for (std::size_t r = 0; r < one.per_run.size(); ++r) {
    EXPECT_EQ(one.per_run[r].end_of_life, three.per_run[r].end_of_life);
    EXPECT_EQ(one.per_run[r].metrics.cumulative_relative_accuracy,
              three.per_run[r].metrics.cumulative_relative_accuracy);
    EXPECT_EQ(one.per_run[r].metrics.convergence, three.per_run[r].metrics.convergence);
  }
  EXPECT_EQ(one.interval_coverage, three.interval_coverage);
  EXPECT_EQ(one.alpha_lambda_pass_fraction, three.alpha_lambda_pass_fraction);
}

// A throw from the cancellation hook (or from a run) stops the hand-out: with one thread and the
// hook throwing before the third run, exactly two runs are done and the exception comes back.
TEST(Synthetic, CancellationHookStopsTheHandOut) {
  const PrognoserModel model = ScrewPrognoser();
  for (const int threads : {1, 2}) {
    std::atomic<int> calls{0}, done{0};
    const auto hook = [&] {
      if (++calls == 3) throw std::runtime_error("cancelled");
    };
    EXPECT_THROW(ForEachRun(model, 1000, threads, [&](int, PrognoserData*) { ++done; }, hook),
                 std::runtime_error);
    if (threads == 1) {
      EXPECT_EQ(done.load(), 2);
    }
    EXPECT_LE(done.load(), 2 + threads);  // the other thread may have started one more
  }
  EvaluationOptions o = SmallEvaluation(50, 1);
  int seen = 0;
  o.between_runs = [&] {
    if (++seen > 1) throw std::runtime_error("cancelled");
  };
  EXPECT_THROW((void)EvaluateSynthetic(model, Mix(), o), std::runtime_error);
  EXPECT_EQ(seen, 2);
}

// The well-specified case is calibrated: over 40 units the 90 % RUL interval holds the truth
// in 75-99 % of the predictions and the 50 % interval in 35-70 % (binomial scatter of
// correlated predictions within a unit), and accuracy at lambda = 0.5 is high.
TEST(Synthetic, WellSpecifiedCaseIsCalibrated) {
  const EvaluationSummary s = EvaluateSynthetic(ScrewPrognoser(), Mix(), SmallEvaluation(40, 2));
  EXPECT_EQ(s.evaluated, 40);
  ASSERT_EQ(s.interval_coverage.size(), 2u);
  EXPECT_GT(s.interval_coverage[1], 0.75);
  EXPECT_LT(s.interval_coverage[1], 0.99);
  EXPECT_GT(s.interval_coverage[0], 0.35);
  EXPECT_LT(s.interval_coverage[0], 0.70);
  EXPECT_GT(s.relative_accuracy_median[5], 0.8);  // lambda = 0.5
  EXPECT_GT(s.prognostic_horizon_fraction_median, 0.3);
}

TEST(Synthetic, MedianDropsNaNAndHandlesInfinity) {
  EXPECT_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(Median({4.0, 1.0, 2.0, 3.0}), 2.5);
  EXPECT_EQ(Median({1.0, std::nan(""), 5.0, 3.0}), 3.0);
  EXPECT_TRUE(std::isinf(Median({1.0, INFINITY, INFINITY})));
  EXPECT_TRUE(std::isnan(Median({})));
}

}  // namespace
}  // namespace emaphm::prognostics
