// fixed_decimals is how every report prints a number: printf's "%.*f", rounding half away from the
// representable value as printf does, with a sign only when negative.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/number_format.h"

using namespace rvinav;

TEST(NumberFormat, FixedDecimalsPrintsWhatReportsShow) {
  EXPECT_EQ(fixed_decimals(7.3, 2), "7.30");
  EXPECT_EQ(fixed_decimals(0.1234, 1), "0.1");
  EXPECT_EQ(fixed_decimals(26.666666, 1), "26.7");
  EXPECT_EQ(fixed_decimals(-0.04, 1), "-0.0");  // printf keeps the sign of a negative that rounds to 0
  EXPECT_EQ(fixed_decimals(-3.25, 2), "-3.25");
  EXPECT_EQ(fixed_decimals(12.5, 0), "12");     // round-half-even on the exact binary value, as printf
  EXPECT_EQ(fixed_decimals(13.5, 0), "14");
  EXPECT_EQ(fixed_decimals(1e6, 3), "1000000.000");
  EXPECT_EQ(fixed_decimals(std::numeric_limits<double>::infinity(), 2), "inf");
  EXPECT_EQ(fixed_decimals(std::nan(""), 2), "nan");
  // Large values do not overflow the buffer into garbage: 1e300 prints all 301 integer digits.
  EXPECT_EQ(fixed_decimals(1e300, 0).size(), 301u);
}
