// Validation of ribbon layouts: lengths, spacing and the input sanity limit on length.
#include "common/ribbon/ribbon_config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace ribo {
namespace {

using ::testing::HasSubstr;

RibbonLayout Fixed(std::uint32_t segments, std::uint32_t spacing) {
  RibbonLayout layout;
  layout.segments = segments;
  layout.motor_spacing = spacing;
  return layout;
}

TEST(RibbonConfig, FixedLengthAboveTheSanityLimitIsRejected) {
  EXPECT_TRUE(ValidateLayout(Fixed(kMaxSegments, 10)).ok());
  // A multiple of the spacing, so only the limit stops it (it would otherwise allocate ~4e9
  // segments).
  const auto huge = ValidateLayout(Fixed(4294967280u, 10));
  ASSERT_FALSE(huge.ok());
  EXPECT_EQ(huge.error(), "ribbon.segments 4294967280 exceeds the limit of 10000 segments");
  EXPECT_THAT(ValidateLayout(Fixed(kMaxSegments + 10, 10)).error(),
              HasSubstr("ribbon.segments 10010 exceeds the limit of 10000"));
}

TEST(RibbonConfig, VariableMaximumAboveTheSanityLimitIsRejected) {
  RibbonLayout layout;
  layout.motor_spacing = 30;
  layout.variable = LengthRange{60, kMaxSegments};
  EXPECT_TRUE(ValidateLayout(layout).ok());
  layout.variable = LengthRange{60, 4294967280u};
  EXPECT_THAT(ValidateLayout(layout).error(),
              HasSubstr("ribbon.variable.max_segments 4294967280 exceeds the limit of 10000"));
}

}  // namespace
}  // namespace ribo
