#include "emaphm/core/random.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

namespace emaphm {
namespace {

TEST(RandomStreamTest, SameSeedAndNameGiveSameSequence) {
  RandomStream a(42, "test.sensor.ram_position"), b(42, "test.sensor.ram_position");
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.NextU64(), b.NextU64());
}

TEST(RandomStreamTest, DifferentNamesOrSeedsDiffer) {
  RandomStream a(42, "a"), b(42, "b"), c(43, "a");
  int same_ab = 0, same_ac = 0;
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.NextU64();
    same_ab += x == b.NextU64();
    same_ac += x == c.NextU64();
  }
  EXPECT_EQ(same_ab, 0);
  EXPECT_EQ(same_ac, 0);
}

TEST(RandomStreamTest, NormalHasUnitMomentsAndUniformRange) {
  // With n = 200000 samples the standard error of the mean is 1/sqrt(n) = 0.0022 and that of
  // the variance sqrt(2/n) = 0.0032; the tolerances are 5 standard errors.
  RandomStream r(7, "moments");
  const int n = 200000;
  double sum = 0, sum2 = 0, sum4 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.Normal();
    sum += x;
    sum2 += x * x;
    sum4 += x * x * x * x;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 0.011);
  EXPECT_NEAR(sum2 / n - mean * mean, 1.0, 0.016);
  EXPECT_NEAR(sum4 / n, 3.0, 0.1);  // kurtosis of a Gaussian
  for (int i = 0; i < 10000; ++i) {
    const double u = r.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(RandomStreamTest, KnownFirstValuesArePinned) {
  // Pins the generator so that a change of algorithm (which would silently change every
  // simulated noise sequence and result file) is caught. Values recorded from this
  // implementation (xoshiro256** seeded by SplitMix64, polar Box-Muller).
  RandomStream r(1, "");
  EXPECT_EQ(r.NextU64(), 14032141331834449566ULL);
  RandomStream s(1, "x");
  EXPECT_DOUBLE_EQ(s.Normal(), 0.35086665689184721);
}

}  // namespace
}  // namespace emaphm

namespace emaphm {
namespace {

// The block stream is the stream's Normal() sequence, draw for draw, across block boundaries.
TEST(NormalBlockStreamTest, SameSequenceAsOneDrawAtATime) {
  RandomStream one(42, "test.sensor.ram_position");
  NormalBlockStream block(42, "test.sensor.ram_position");
  for (int i = 0; i < 5 * NormalBlockStream::kBlock + 7; ++i) {
    const double a = one.Normal();
    const double b = block.Next();
    ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << i;
  }
}

}  // namespace
}  // namespace emaphm
