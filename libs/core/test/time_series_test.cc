#include "emaphm/core/time_series.h"

#include <gtest/gtest.h>

#include "emaphm/core/error.h"

namespace emaphm {
namespace {

TEST(TimeSeriesTest, ValidateFindsLengthMismatchAndNonMonotonicTime) {
  TimeSeries ts;
  ts.time() = {0.0, 0.1, 0.2};
  ts.Add("a", "m", "", {1, 2, 3});
  EXPECT_EQ(ts.Validate(), "");
  ts.Add("b", "A", "", {1, 2});
  EXPECT_NE(ts.Validate().find("'b' has 2 samples but time has 3"), std::string::npos);
  ts.channels().pop_back();
  ts.time()[2] = 0.1;
  EXPECT_NE(ts.Validate().find("not strictly increasing at sample 2"), std::string::npos);
}

TEST(TimeSeriesTest, GetThrowsForMissingChannel) {
  TimeSeries ts;
  ts.Add("a", "m");
  EXPECT_EQ(ts.Get("a").unit, "m");
  EXPECT_THROW((void)ts.Get("nope"), InputError);
  EXPECT_EQ(ts.Find("nope"), nullptr);
}

}  // namespace
}  // namespace emaphm
