#include "emaphm/core/units.h"

#include <gtest/gtest.h>

#include "emaphm/core/error.h"

namespace emaphm {
namespace {

TEST(UnitsTest, ConvertsToAndFromSi) {
  EXPECT_DOUBLE_EQ(ToSi(40.0, "kgf"), 392.266);  // 40 * 9.80665
  EXPECT_DOUBLE_EQ(ToSi(120.0, "mm"), 0.12);
  EXPECT_DOUBLE_EQ(ToSi(25.0, "degC"), 298.15);
  EXPECT_NEAR(ToSi(3000.0, "rpm"), 314.159265358979, 1e-9);
  EXPECT_DOUBLE_EQ(FromSi(298.15, "degC"), 25.0);
  EXPECT_DOUBLE_EQ(FromSi(ToSi(1.234, "mH"), "mH"), 1.234);
}

TEST(UnitsTest, DimensionsAreCompared) {
  EXPECT_TRUE(SameDimension("mm", "m"));
  EXPECT_TRUE(SameDimension("kgf", "N"));
  EXPECT_TRUE(SameDimension("degC", "K"));
  EXPECT_FALSE(SameDimension("mm", "A"));
  EXPECT_FALSE(SameDimension("N", "N*m"));
  EXPECT_FALSE(SameDimension("furlong", "m"));
}

TEST(UnitsTest, UnknownUnitIsInputError) {
  EXPECT_THROW((void)ToSi(1.0, "furlong"), InputError);
}

}  // namespace
}  // namespace emaphm
