// Box plans: merged straight runs are the same solid as their segments; the collision rule.
#include "worker/sim/body_plan.h"

#include <gtest/gtest.h>

#include "common/ribbon/fold_pattern.h"
#include "tests/common/test_patterns.h"

namespace ribo {
namespace {

FoldedRibbon Fold(const std::string& text, std::uint32_t spacing) {
  const Result<FoldPattern> pattern = ParseFoldPattern(text, spacing);
  EXPECT_TRUE(pattern.ok()) << pattern.error();
  return FoldRibbon(pattern.ok() ? *pattern : FoldPattern{}, spacing, FoldingConfig{});
}

TEST(PlanBoxes, OnePerSegmentIsTheSegments) {
  const FoldedRibbon ribbon = Fold(testing::CrossingPattern(), 10);
  const std::vector<PartBox> boxes = PlanBoxes(ribbon, BoxPlan::kOnePerSegment);
  ASSERT_EQ(boxes.size(), 60u);
  for (std::uint32_t s = 0; s < 60; ++s) {
    EXPECT_EQ(boxes[s].first_segment, s);
    EXPECT_EQ(boxes[s].last_segment, s);
    EXPECT_EQ(boxes[s].part, s / 10);
    EXPECT_EQ(boxes[s].center, ribbon.segments[s].center);
    EXPECT_EQ(boxes[s].half_extents, ribbon.half_extents);
  }
}

TEST(PlanBoxes, AStraightPartIsOneLongBox) {
  const FoldedRibbon ribbon = Fold(std::string(30, '.'), 10);
  const std::vector<PartBox> boxes = PlanBoxes(ribbon, BoxPlan::kStraightRunsMerged);
  ASSERT_EQ(boxes.size(), 3u);
  for (std::uint32_t p = 0; p < 3; ++p) {
    EXPECT_EQ(boxes[p].part, p);
    EXPECT_EQ(boxes[p].first_segment, 10 * p);
    EXPECT_EQ(boxes[p].last_segment, 10 * p + 9);
    EXPECT_DOUBLE_EQ(boxes[p].half_extents.x(), 2.5);  // Ten segments of 0.5 m.
    EXPECT_DOUBLE_EQ(boxes[p].half_extents.y(), 0.2);
    EXPECT_NEAR(boxes[p].center.x(), 5.0 * p + 2.5, 1e-12);
  }
}

TEST(PlanBoxes, FoldsAndPartBoundariesEndARun) {
  // Part 0 folds before segment 4, part 1 is straight, part 2 folds before 23 and 27.
  const FoldedRibbon ribbon = Fold(testing::PatternWith(30, {{4, 'U'}, {23, 'L'}, {27, 'R'}}), 10);
  const std::vector<PartBox> boxes = PlanBoxes(ribbon, BoxPlan::kStraightRunsMerged);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> runs;
  for (const PartBox& box : boxes) runs.emplace_back(box.first_segment, box.last_segment);
  const std::vector<std::pair<std::uint32_t, std::uint32_t>> expected = {
      {0, 3}, {4, 9}, {10, 19}, {20, 22}, {23, 26}, {27, 29}};
  EXPECT_EQ(runs, expected);
}

TEST(PlanBoxes, MergedBoxesAreTheSameSolid) {
  // Volume and volume-weighted centre of every part agree with its segments'.
  const FoldedRibbon ribbon = Fold(testing::CrossingPattern(), 20);
  const std::vector<PartBox> merged = PlanBoxes(ribbon, BoxPlan::kStraightRunsMerged);
  ASSERT_LT(merged.size(), 20u);
  for (std::uint32_t part = 0; part < ribbon.num_parts(); ++part) {
    double volume = 0;
    Eigen::Vector3d moment = Eigen::Vector3d::Zero();
    std::uint32_t segments = 0;
    for (const PartBox& box : merged) {
      if (box.part != part) continue;
      const double v = 8 * box.half_extents.prod();
      volume += v;
      moment += v * box.center;
      segments += box.last_segment - box.first_segment + 1;
      // The box spans exactly its segments: its ends are theirs.
      const Eigen::Vector3d f = box.axes.col(0);
      const double half = ribbon.half_extents.x();
      EXPECT_NEAR((box.center - box.half_extents.x() * f -
                   (ribbon.segments[box.first_segment].center - half * f))
                      .norm(),
                  0.0, 1e-12);
      EXPECT_NEAR((box.center + box.half_extents.x() * f -
                   (ribbon.segments[box.last_segment].center + half * f))
                      .norm(),
                  0.0, 1e-12);
    }
    EXPECT_EQ(segments, 20u);
    const double segment_volume = 8 * ribbon.half_extents.prod();
    EXPECT_NEAR(volume, 20 * segment_volume, 1e-12);
    Eigen::Vector3d expected = Eigen::Vector3d::Zero();
    for (std::uint32_t s = 20 * part; s < 20 * (part + 1); ++s) {
      expected += segment_volume * ribbon.segments[s].center;
    }
    EXPECT_NEAR((moment - expected).norm(), 0.0, 1e-12);
  }
}

PartBox Box(std::uint32_t part, std::uint32_t first, std::uint32_t last) {
  PartBox box;
  box.part = part;
  box.first_segment = first;
  box.last_segment = last;
  return box;
}

TEST(BoxesMayTouch, DifferentPartsButNotAcrossAHinge) {
  // Spacing 10: parts 0 = [0, 9], 1 = [10, 19], 2 = [20, 29].
  EXPECT_FALSE(BoxesMayTouch(Box(0, 0, 4), Box(0, 5, 9)));    // One rigid part.
  EXPECT_FALSE(BoxesMayTouch(Box(0, 9, 9), Box(1, 10, 10)));  // The two at the hinge.
  EXPECT_FALSE(BoxesMayTouch(Box(1, 10, 19), Box(0, 5, 9)));  // Merged boxes at the hinge.
  EXPECT_TRUE(BoxesMayTouch(Box(0, 8, 8), Box(1, 10, 10)));   // Neighbouring parts.
  EXPECT_TRUE(BoxesMayTouch(Box(0, 0, 4), Box(1, 10, 19)));   // Away from the hinge.
  EXPECT_TRUE(BoxesMayTouch(Box(0, 0, 9), Box(2, 20, 29)));   // Two motors apart.
  EXPECT_TRUE(BoxesMayTouch(Box(2, 20, 29), Box(0, 0, 9)));   // Symmetric.
}

}  // namespace
}  // namespace ribo
