// The lost-motion indicator against its closed form: a deflection built from the model
// delta = c0 + F / k + (b / 2) sgn F is read back exactly, the sigma matches the scatter of the
// estimate over noisy replicates, and a check the play is not observable in is an error.
#include "emaphm/prognostics/lost_motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "emaphm/core/error.h"
#include "emaphm/core/random.h"

namespace emaphm::prognostics {
namespace {

constexpr double kR = 5.0e-3 / (2.0 * std::numbers::pi * 3.0);  // lead 5 mm, gearbox 3

struct Check {
  std::vector<double> t, theta, x, f;
};

// 3 s at 1 kHz: ram sine 0.05 + 0.02 sin(pi t), load 3 kN sin(2 pi t) (the bundled screw
// check's); ram sensor noise `noise` [m].
Check MakeCheck(double backlash, double stiffness, double noise, uint64_t seed) {
  Check c;
  RandomStream rng(seed, "lost_motion_test");
  for (int i = 0; i < 3000; ++i) {
    const double t = 1e-3 * i;
    const double f = 3000.0 * std::sin(2.0 * std::numbers::pi * t);
    const double x = 0.05 + 0.02 * std::sin(std::numbers::pi * t);
    const double delta = 1.0e-5 + f / stiffness + 0.5 * backlash * (f > 0 ? 1.0 : -1.0);
    c.t.push_back(t);
    c.f.push_back(f);
    c.x.push_back(x + noise * rng.Normal());
    c.theta.push_back((x + delta) / kR);
  }
  return c;
}

LostMotionOptions Options() {
  LostMotionOptions o;
  o.transmission = kR;
  return o;
}

TEST(LostMotion, ReadsTheModelBackExactly) {
  const Check c = MakeCheck(80.0e-6, 1.5e8, 0.0, 1);
  const LostMotionEstimate e = EstimateLostMotion(c.t, c.theta, c.x, c.f, Options());
  EXPECT_NEAR(e.backlash, 80.0e-6, 1e-12);
  EXPECT_NEAR(e.compliance, 1.0 / 1.5e8, 1e-15);
  EXPECT_NEAR(e.offset, 1.0e-5, 1e-12);
  // Zero crossings at 0, 0.5, ..., 3 s; reversals at the five inside. |F| < 500 N within
  // asin(1/6) / (2 pi) = 26.6 ms of a crossing; after a reversal 50 ms more are left out once
  // |F| >= 500 N. Left out: 27 (t = 0) + 5 x (26.6 + 26.6 + 50) + 27 (t = 3) = 570: 2430.
  EXPECT_EQ(e.reversals, 5);
  EXPECT_NEAR(e.samples, 2430, 3);
}

// sigma is the estimate's own scatter: over 200 noisy replicates (white ram-sensor noise 5 um)
// the standard deviation of b matches the mean reported sigma within 15 % (the sampling error
// of a standard deviation from 200 draws is 5 %), and the estimate is unbiased within 3 s.e.
TEST(LostMotion, SigmaIsTheScatterOfTheEstimate) {
  double sum = 0.0, sum2 = 0.0, sigma = 0.0;
  const int n = 200;
  for (int r = 0; r < n; ++r) {
    const Check c = MakeCheck(40.0e-6, 1.5e8, 5.0e-6, 100 + r);
    const LostMotionEstimate e = EstimateLostMotion(c.t, c.theta, c.x, c.f, Options());
    sum += e.backlash;
    sum2 += e.backlash * e.backlash;
    sigma += e.sigma / n;
  }
  const double mean = sum / n, sd = std::sqrt((sum2 - n * mean * mean) / (n - 1));
  EXPECT_NEAR(sd, sigma, 0.15 * sigma);
  EXPECT_NEAR(mean, 40.0e-6, 3.0 * sd / std::sqrt(n));
  // The jump is read against the compliance slope: sigma is well above the no-compliance
  // 2 x 5 um / sqrt(2588) = 0.20 um but of the same order.
  EXPECT_GT(sigma, 0.20e-6);
  EXPECT_LT(sigma, 1.0e-6);
}

TEST(LostMotion, APlayThatIsNotObservableIsAnError) {
  Check c = MakeCheck(50.0e-6, 1.5e8, 0.0, 1);
  for (double& f : c.f) f = 2000.0 + std::abs(f);  // one flank only (the bearing check's load)
  EXPECT_THROW((void)EstimateLostMotion(c.t, c.theta, c.x, c.f, Options()), InputError);
  Check d = MakeCheck(50.0e-6, 1.5e8, 0.0, 1);
  d.f.pop_back();
  EXPECT_THROW((void)EstimateLostMotion(d.t, d.theta, d.x, d.f, Options()), InputError);
  LostMotionOptions bad = Options();
  bad.transmission = 0.0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_THROW((void)EstimateLostMotion(d.t, d.theta, d.x, d.t, bad), InputError);
}

}  // namespace
}  // namespace emaphm::prognostics
