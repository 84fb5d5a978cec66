// The folded ribbon's descriptors for the search modes beyond the paper.
#include "common/ribbon/morphology.h"

#include <gtest/gtest.h>

#include <string>

#include "tests/common/test_patterns.h"

namespace ribo {
namespace {

Morphology Of(const std::string& text, std::uint32_t spacing) {
  Result<FoldPattern> pattern = ParseFoldPattern(text, spacing);
  EXPECT_TRUE(pattern.ok()) << pattern.error();
  const FoldPattern folds = pattern.ok() ? *pattern : FoldPattern(spacing, Fold::kNone);
  return MorphologyOf(folds, FoldRibbon(folds, spacing, FoldingConfig{}));
}

TEST(Morphology, AStraightRibbonReachesItsLengthAndIsFlat) {
  const Morphology m = Of(std::string(60, '.'), 10);
  EXPECT_NEAR(m.end_point.x(), 30.0, 1e-12);  // 60 segments of 0.5 m.
  EXPECT_NEAR(m.end_point.y(), 0.0, 1e-12);
  EXPECT_NEAR(m.end_point.z(), 0.0, 1e-12);
  EXPECT_NEAR(m.extents.x(), 30.0, 1e-12);
  EXPECT_NEAR(m.extents.y(), 0.4, 1e-12);
  EXPECT_NEAR(m.extents.z(), 0.1, 1e-12);
  EXPECT_NEAR(m.height_ratio, 0.1 / 30.0, 1e-12);
  EXPECT_EQ(m.fold_share, 0.0);
}

TEST(Morphology, FoldsRaiseTheRibbonAndCount) {
  // Two up folds of 45 degrees: the rest of the ribbon rises straight up.
  const Morphology m = Of(testing::PatternWith(60, {{5, 'U'}, {6, 'U'}}), 10);
  EXPECT_NEAR(m.fold_share, 2.0 / 60.0, 1e-12);
  EXPECT_GT(m.end_point.z(), 25.0);
  EXPECT_LT(m.end_point.x(), 5.0);
  EXPECT_GT(m.height_ratio, 5.0);  // Taller than long.
}

TEST(Morphology, LeftAndRightFoldsSpreadTheRibbonSideways) {
  const Morphology left = Of(testing::PatternWith(60, {{5, 'L'}, {6, 'L'}}), 10);
  const Morphology right = Of(testing::PatternWith(60, {{5, 'R'}, {6, 'R'}}), 10);
  EXPECT_GT(left.end_point.y(), 20.0);
  EXPECT_NEAR(right.end_point.y(), -left.end_point.y(), 1e-9);
  EXPECT_NEAR(left.extents.z(), 0.1, 1e-12);  // Still flat on the ground.
}

}  // namespace
}  // namespace ribo
