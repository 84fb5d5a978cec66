// Numbers and counts as the files and messages write them.
#include "common/util/number_text.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace ribo {
namespace {

TEST(NumberText, RoundTripKeepsEveryBit) {
  for (const double v :
       {0.1, 1.0 / 3.0, 15.229527347, -2.5e-300, 1e300, std::nextafter(1.0, 2.0)}) {
    EXPECT_EQ(std::stod(RoundTrip(v)), v) << RoundTrip(v);
  }
  EXPECT_EQ(RoundTrip(0.5), "0.5");
}

TEST(NumberText, FixedHasItsDigitsEvenForTheLargestDouble) {
  EXPECT_EQ(Fixed(2.345, 2), "2.35");
  EXPECT_EQ(Fixed(-0.004, 2), "-0.00");
  EXPECT_EQ(Fixed(3.0, 0), "3");
  const std::string largest = Fixed(std::numeric_limits<double>::max(), 2);
  EXPECT_EQ(largest.size(), 309u + 3u);  // 309 digits, the point and two places.
}

TEST(NumberText, ACountTakesItsNounsPluralUnlessOne) {
  EXPECT_EQ(Count(1, "motor"), "1 motor");
  EXPECT_EQ(Count(0, "motor"), "0 motors");
  EXPECT_EQ(Count(14, "run"), "14 runs");
}

}  // namespace
}  // namespace ribo
