#include "emaphm/prognostics/prognoser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "emaphm/core/error.h"

namespace emaphm::prognostics {
namespace {

namespace dg = emaphm::degradation;

dg::Usage OneSegment(double temperature, double force, double speed) {
  dg::Usage u;
  u.segments = {{"duty", 1.0, {temperature, force, speed}}};
  return u;
}

// Pure Archard bearing wear at 100 W: a = 1e-8 x 0.3 x 100 / 7e9 = 4.285714e-17 m^3/s; the
// threshold 0.1 is V_th = 1e-9 m^3, reached after T = V_th / (m a) = 2.333333e7 s / m.
PrognoserModel LinearWear(int particles, double scatter) {
  dg::ProgressionModel p = dg::DefaultProgression(dg::Mechanism::kBearingWear);
  p.wear.feedback_severity = 0.0;
  p.wear.coefficient_scatter = scatter;
  PrognoserOptions o;
  o.particles = particles;
  o.prediction_samples = particles;
  o.end_of_life_severity = 0.1;
  return MakePrognoserModel(p, OneSegment(300.0, 2000.0, 0.05), o);
}

// Before any measurement the prediction is the prior's: T = 2.333e7 s / m with
// ln m ~ N(0, 0.5^2), so ln T ~ N(ln 2.333e7, 0.5^2): median 2.333e7 s, quantile
// Phi(1) = 0.8413 at 2.333e7 e^0.5 = 3.847e7 s, Phi(-1) = 0.1587 at 2.333e7 e^-0.5 = 1.415e7 s.
// Sampling error of 20000 draws: ~0.9 % on the median, ~1.3 % on the tails.
TEST(Prognoser, PriorPredictionIsTheLognormalClosedForm) {
  const PrognoserModel model = LinearWear(20000, 0.5);
  PrognoserData data(model);
  Initialize(model, &data, 0.0);
  RulPrediction p;
  Predict(model, &data, &p);
  EXPECT_NEAR(p.Median() / 2.333333e7, 1.0, 0.02);
  EXPECT_NEAR(p.Quantile(0.8413) / 3.847e7, 1.0, 0.03);
  EXPECT_NEAR(p.Quantile(0.1587) / 1.415e7, 1.0, 0.03);
  // After 1e7 s without measurements every sample is 1e7 s closer (those already past EoL are 0).
  Propagate(model, &data, 1.0e7, model.expected_stress);
  RulPrediction later;
  Predict(model, &data, &later);
  EXPECT_NEAR(later.Median() / (2.333333e7 - 1.0e7), 1.0, 0.05);
  EXPECT_EQ(later.quantiles[0], 0.0);
}

// A unit whose wear coefficient is 1.6 x nominal (ln m = 0.47), measured every 2e5 s with
// sigma 0.002 up to severity ~0.05: the filter recovers ln m within a few of its sigma, and the
// RUL from t = 7.2e6 s (true EoL 2.333e7 / 1.6 = 1.458e7 s) within 5 %.
TEST(Prognoser, RecoversTheWearRateOfAUnit) {
  const PrognoserModel model = LinearWear(2000, 0.5);
  PrognoserData data(model);
  Initialize(model, &data, 0.0);
  const double m_true = 1.6, a = 4.285714e-17 * m_true;
  RandomStream noise(5, "measurement");
  double t = 0.0;
  for (int k = 1; k <= 36; ++k) {
    t = 2.0e5 * k;
    const double y = 1e8 * a * t + 0.002 * noise.Normal();
    Update(model, &data, t, y, 0.002);
  }
  const FilterEstimate e = Estimate(model, data);
  EXPECT_NEAR(e.log_rate_mean[0], std::log(m_true), 3.0 * e.log_rate_sd[0] + 0.01);
  EXPECT_LT(e.log_rate_sd[0], 0.1);
  EXPECT_NEAR(e.severity_mean, 1e8 * a * t, 0.003);
  RulPrediction p;
  Predict(model, &data, &p);
  const double true_rul = 2.333333e7 / m_true - t;
  EXPECT_NEAR(p.Median() / true_rul, 1.0, 0.05);
  EXPECT_LT(p.Quantile(0.05), true_rul);
  EXPECT_GT(p.Quantile(0.95), true_rul);
  EXPECT_EQ(data.updates, 36);
  EXPECT_GT(data.resamplings, 0);
}

// Survival: insulation with the median unit initiating at c = D_init L_ref / AF, observed
// unshorted (s = 0 +- 0.005) until t = c. With ln m_L ~ N(0, sigma^2), sigma = 0.3, the
// posterior of ln m_L is truncated above at ln(c / t) = 0, so its median is
// sigma Phi^-1(0.25) = -0.3 x 0.6745 and the median time to initiation c e^0.20235 = 1.2243 c.
// With growth_scatter 0 the growth from s_0 = 0.02 to 0.3 adds ln 15 / (r_ref AF) exactly.
TEST(Prognoser, ObservedSurvivalTruncatesTheLifePrior) {
  dg::ProgressionModel p = dg::DefaultProgression(dg::Mechanism::kInsulation);
  p.insulation.reference_life = 1.0e5;
  p.insulation.growth_rate = 1.0e-3;
  p.insulation.life_scatter = 0.3;
  p.insulation.growth_scatter = 0.0;
  PrognoserOptions o;
  o.particles = 20000;
  o.prediction_samples = 20000;
  o.end_of_life_severity = 0.3;
  const PrognoserModel model = MakePrognoserModel(p, OneSegment(428.15, 0.0, 0.0), o);
  const double c = 1.0e5, growth = std::log(15.0) / 1.0e-3;
  PrognoserData data(model);
  Initialize(model, &data, 0.0);
  RulPrediction prior;
  Predict(model, &data, &prior);
  EXPECT_NEAR(prior.Median() / (c + growth), 1.0, 0.02);
  for (int k = 1; k <= 100; ++k) Update(model, &data, c * k / 100.0, 0.0, 0.005);
  RulPrediction post;
  Predict(model, &data, &post);
  EXPECT_NEAR(post.Median() / (0.2243 * c + growth), 1.0, 0.03);
  // Nothing predicts a failure before the growth time: no surviving particle is shorted.
  EXPECT_GT(post.Quantile(0.01), 0.95 * growth);
}

TEST(Prognoser, SameSeedSameBitsDifferentSeedDiffers) {
  const PrognoserModel model = LinearWear(500, 0.5);
  auto run = [](const PrognoserModel& m) {
    PrognoserData d(m);
    Initialize(m, &d, 0.0);
    for (int k = 1; k <= 10; ++k) Update(m, &d, 1e6 * k, 0.004 * k, 0.002);
    RulPrediction p;
    Predict(m, &d, &p);
    return p;
  };
  const RulPrediction a = run(model), b = run(model);
  for (int k = 0; k < kQuantileCount; ++k) ASSERT_EQ(a.quantiles[k], b.quantiles[k]);
  PrognoserModel other = model;
  other.options.seed = 2;
  EXPECT_NE(run(other).Median(), a.Median());
  // Re-initialising the same data replays the same sequence.
  PrognoserData d(model);
  Initialize(model, &d, 0.0);
  Update(model, &d, 1e6, 0.01, 0.002);
  Initialize(model, &d, 0.0);
  for (int k = 1; k <= 10; ++k) Update(model, &d, 1e6 * k, 0.004 * k, 0.002);
  RulPrediction c;
  Predict(model, &d, &c);
  EXPECT_EQ(c.Median(), a.Median());
}

TEST(Prognoser, DriftingRatesWidenThePrediction) {
  // With a random walk on ln m the spread of the RUL grows beyond the prior's (same median).
  PrognoserModel steady = LinearWear(4000, 0.2);
  PrognoserModel drifting = steady;
  drifting.progression.wear.rate_volatility = 0.5 / std::sqrt(2.333333e7);
  auto spread = [](const PrognoserModel& m) {
    PrognoserData d(m);
    Initialize(m, &d, 0.0);
    RulPrediction p;
    Predict(m, &d, &p);
    return std::log(p.Quantile(0.9) / p.Quantile(0.1));
  };
  // ln T spread 2 x 1.2816 x 0.2 = 0.513 without drift; the drift of the time-averaged rate
  // adds about 0.5 / sqrt(3) in sd: sqrt(0.2^2 + 0.289^2) = 0.351 -> 0.90.
  EXPECT_NEAR(spread(steady), 0.513, 0.04);
  EXPECT_NEAR(spread(drifting), 0.90, 0.12);
}

// IG(mean 2, shape 8): mean 2, variance mean^3 / shape = 1; 200000 draws give the mean to
// +-0.0022 and the variance to ~+-0.01 (one standard error), so 5 standard errors.
TEST(Prognoser, InverseGaussianMoments) {
  RandomStream rng(3, "ig");
  const int n = 200000;
  double s1 = 0.0, s2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double x = SampleInverseGaussian(2.0, 8.0, &rng);
    ASSERT_GT(x, 0.0);
    s1 += x;
    s2 += x * x;
  }
  const double mean = s1 / n;
  EXPECT_NEAR(mean, 2.0, 0.011);
  EXPECT_NEAR(s2 / n - mean * mean, 1.0, 0.05);
}

TEST(Prognoser, NonFiniteMeasurementsOnlyPropagate) {
  const PrognoserModel model = LinearWear(100, 0.5);
  PrognoserData data(model);
  Initialize(model, &data, 0.0);
  Update(model, &data, 1e5, std::nan(""), 0.002);
  Update(model, &data, 2e5, 0.001, std::nan(""));
  Update(model, &data, 3e5, 0.001, 0.0);
  EXPECT_EQ(data.skipped, 3);
  EXPECT_EQ(data.updates, 0);
  EXPECT_EQ(data.time, 3e5);
}

TEST(Prognoser, InvalidOptionsAreBadInput) {
  dg::ProgressionModel p = dg::DefaultProgression(dg::Mechanism::kScrewWear);
  PrognoserOptions o;
  EXPECT_THROW((void)MakePrognoserModel(p, OneSegment(300, 1, 1), o), InputError);  // no EoL
  o.end_of_life_severity = 1e-4;
  o.particles = 1;
  std::string err;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_NE(err.find("particles"), std::string::npos);
  o.particles = 100;
  EXPECT_NO_THROW((void)MakePrognoserModel(p, OneSegment(300, 1, 1), o));
  dg::Usage bad = OneSegment(300, 1, 1);
  bad.segments[0].fraction = 0.5;
  EXPECT_THROW((void)MakePrognoserModel(p, bad, o), InputError);
}

}  // namespace
}  // namespace emaphm::prognostics
