// The text form of fold patterns and its errors.
#include "common/ribbon/fold_pattern.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace ribo {
namespace {

using ::testing::HasSubstr;

TEST(FoldPattern, RoundTripsThroughText) {
  const std::string text =
      "..U.D"
      ".L.R."
      ".....";
  Result<FoldPattern> pattern = ParseFoldPattern(text, 5);
  ASSERT_TRUE(pattern.ok()) << pattern.error();
  EXPECT_EQ((*pattern)[2], Fold::kUp);
  EXPECT_EQ((*pattern)[4], Fold::kDown);
  EXPECT_EQ((*pattern)[5], Fold::kNone);
  EXPECT_EQ(FormatFoldPattern(*pattern), text);
}

TEST(FoldPattern, FoldAtAMotorBoundaryNamesThePosition) {
  Result<FoldPattern> pattern = ParseFoldPattern("..........L.........", 10);
  ASSERT_FALSE(pattern.ok());
  EXPECT_THAT(pattern.error(), HasSubstr("position 10"));
  EXPECT_THAT(pattern.error(), HasSubstr("motor boundary"));
}

TEST(FoldPattern, FoldBeforeTheFirstSegmentIsAnError) {
  EXPECT_THAT(ParseFoldPattern("U.........", 10).error(), HasSubstr("position 0"));
}

TEST(FoldPattern, UnknownCharacterNamesThePosition) {
  Result<FoldPattern> pattern = ParseFoldPattern("...x......", 10);
  ASSERT_FALSE(pattern.ok());
  EXPECT_THAT(pattern.error(), HasSubstr("position 3: 'x' is not one of . U D L R"));
}

TEST(FoldPattern, LengthMustBeAMultipleOfTheSpacing) {
  EXPECT_THAT(ParseFoldPattern("...........", 10).error(), HasSubstr("11 segments"));
  EXPECT_FALSE(ParseFoldPattern("", 10).ok());
}

TEST(FoldPattern, MirrorExchangesLeftAndRightOnly) {
  Result<FoldPattern> pattern = ParseFoldPattern(".LRUD", 5);
  ASSERT_TRUE(pattern.ok());
  EXPECT_EQ(FormatFoldPattern(MirrorLeftRight(*pattern)), ".RLUD");
}

}  // namespace
}  // namespace ribo
