#include "vega.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>


namespace emaphm::report {
namespace {

TEST(MinMaxEnvelope, ShortSeriesKeepsEverySample) {
  const std::vector<double> v = {3, 1, 2};
  EXPECT_EQ(MinMaxEnvelope(v, 4), (std::vector<std::size_t>{0, 1, 2}));
}

TEST(MinMaxEnvelope, HandWorkedBuckets) {
  // 8 samples, 4 points -> 2 buckets [0, 4) and [4, 8).
  // Bucket 0: min -3 at 3, max 5 at 1 -> {1, 3}; bucket 1: min 0 at 7, max 7 at 6 -> {6, 7}.
  const std::vector<double> v = {0, 5, 1, -3, 2, 2, 7, 0};
  EXPECT_EQ(MinMaxEnvelope(v, 4), (std::vector<std::size_t>{1, 3, 6, 7}));
}

TEST(MinMaxEnvelope, ConstantBucketGivesOneIndexAndNanBucketItsFirst) {
  const std::vector<double> v = {1, 1, 1, 1, NAN, NAN, NAN, NAN, 2, 9, 2, 2};
  // 12 samples, 6 points -> 3 buckets of 4.
  EXPECT_EQ(MinMaxEnvelope(v, 6), (std::vector<std::size_t>{0, 4, 8, 9}));
}

TEST(MinMaxEnvelope, LongSeriesKeepsPeaksWithinTheBound) {
  // A slow sine with a one-sample spike (+50) and a one-sample dip (-40) in 100,000 samples.
  std::vector<double> v(100000);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::sin(1e-4 * static_cast<double>(i));
  v[31415] = 50.0;
  v[77777] = -40.0;
  const auto keep = MinMaxEnvelope(v, 1000);
  EXPECT_LE(keep.size(), 1000u);
  EXPECT_GE(keep.size(), 500u);
  EXPECT_TRUE(std::is_sorted(keep.begin(), keep.end()));
  EXPECT_EQ(std::adjacent_find(keep.begin(), keep.end()), keep.end());  // no repeats
  EXPECT_NE(std::find(keep.begin(), keep.end(), 31415u), keep.end());
  EXPECT_NE(std::find(keep.begin(), keep.end(), 77777u), keep.end());
  double lo = 1e9, hi = -1e9;
  for (std::size_t i : keep) {
    lo = std::min(lo, v[i]);
    hi = std::max(hi, v[i]);
  }
  EXPECT_EQ(lo, -40.0);
  EXPECT_EQ(hi, 50.0);
}

TEST(Round6, SixSignificantDigits) {
  EXPECT_EQ(Round6(0.123456789), 0.123457);
  EXPECT_EQ(Round6(123456789.0), 123457000.0);
  EXPECT_EQ(Round6(-2.5e-7), -2.5e-7);
  EXPECT_TRUE(std::isnan(Round6(NAN)));
  EXPECT_TRUE(Number(INFINITY).is_null());
}

TEST(ActiveIntervals, FromFirstActiveToFirstInactiveSample) {
  const std::vector<double> t = {0, 1, 2, 3, 4, 5};
  const std::vector<int> a = {0, 1, 1, 0, 1, 1};
  const auto v = ActiveIntervals(
      t, [&](std::size_t i) { return a[i] == 1; }, "x");
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[0].x0, 1);
  EXPECT_EQ(v[0].x1, 3);
  EXPECT_EQ(v[1].x0, 4);
  EXPECT_EQ(v[1].x1, 5);  // active to the end: the last sample
  const auto merged = ActiveIntervals(
      t, [&](std::size_t i) { return a[i] == 1; }, "x", 1);
  ASSERT_EQ(merged.size(), 1u);
  EXPECT_EQ(merged[0].x1, 5);
}

}  // namespace
}  // namespace emaphm::report
