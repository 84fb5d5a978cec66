// Oriented-box overlap and the folding collision rule (paper, section 4.1).
#include "common/ribbon/fold_collision.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "common/ribbon/box_overlap.h"
#include "tests/common/test_patterns.h"

namespace ribo {
namespace {

OrientedBox UnitBox(const Eigen::Vector3d& center,
                    const Eigen::Matrix3d& axes = Eigen::Matrix3d::Identity()) {
  return {center, axes, Eigen::Vector3d(0.5, 0.5, 0.5)};
}

TEST(BoxOverlap, CoincidentAndInterpenetratingBoxesOverlap) {
  EXPECT_TRUE(BoxesOverlap(UnitBox({0, 0, 0}), UnitBox({0, 0, 0}), 0.001));
  EXPECT_TRUE(BoxesOverlap(UnitBox({0, 0, 0}), UnitBox({0.998, 0, 0}), 0.001));
}

TEST(BoxOverlap, BoxesThatOnlyTouchDoNotOverlap) {
  EXPECT_FALSE(BoxesOverlap(UnitBox({0, 0, 0}), UnitBox({1.0, 0, 0}), 0.001));
  EXPECT_FALSE(BoxesOverlap(UnitBox({0, 0, 0}), UnitBox({0.9995, 0, 0}), 0.001));   // Within 1 mm.
  EXPECT_FALSE(BoxesOverlap(UnitBox({0, 0, 0}), UnitBox({1.0, 1.0, 1.0}), 0.001));  // Corners.
}

TEST(BoxOverlap, RotatedBoxes) {
  const Eigen::Matrix3d r45 =
      Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // A diamond's corner reaches sqrt(0.5) = 0.707 from its centre.
  EXPECT_TRUE(BoxesOverlap(UnitBox({0, 0, 0}), UnitBox({1.2, 0, 0}, r45), 0.001));
  EXPECT_FALSE(BoxesOverlap(UnitBox({0, 0, 0}), UnitBox({1.22, 0, 0}, r45), 0.001));
}

TEST(BoxOverlap, EdgeEdgeSeparationNeedsACrossAxis) {
  // Two long bars crossing at right angles in plan, one above the other: only the axis
  // x cross y (= z) separates them, which a face axis test also finds; tilt them so that
  // only an edge-edge axis does.
  const Eigen::Matrix3d a =
      Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::Matrix3d b =
      Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const OrientedBox bar_a{{0, 0, 0}, a, Eigen::Vector3d(2, 0.1, 0.1)};
  OrientedBox bar_b{{0, 0, 0.5}, b, Eigen::Vector3d(0.1, 2, 0.1)};
  EXPECT_FALSE(BoxesOverlap(bar_a, bar_b, 0.001));
  bar_b.center.z() = 0.1;
  EXPECT_TRUE(BoxesOverlap(bar_a, bar_b, 0.001));
}

FoldedRibbon Fold(const std::string& text, std::uint32_t spacing) {
  Result<FoldPattern> pattern = ParseFoldPattern(text, spacing);
  EXPECT_TRUE(pattern.ok()) << pattern.error();
  return FoldRibbon(pattern.ok() ? *pattern : FoldPattern{}, spacing, FoldingConfig{});
}

TEST(FoldCollision, StraightRibbonIsLegal) {
  EXPECT_FALSE(FindFoldCollision(Fold(std::string(300, '.'), 10), 0.001).has_value());
}

TEST(FoldCollision, FoldingBackAcrossTwoMotorsIsACollision) {
  const FoldedRibbon ribbon = Fold(testing::CrossingPattern(), 10);
  const auto collision = FindFoldCollision(ribbon, 0.001);
  ASSERT_TRUE(collision.has_value());
  EXPECT_EQ(*collision, (SegmentPair{2, 23}));
  EXPECT_GE(collision->second / 10 - collision->first / 10, 2u);
}

TEST(FoldCollision, TheSameOverlapBetweenNeighbouringPartsIsAllowed) {
  const FoldedRibbon ribbon = Fold(testing::CrossingPattern(), 20);
  const auto box = [&](std::uint32_t s) {
    return OrientedBox{ribbon.segments[s].center, ribbon.segments[s].axes, ribbon.half_extents};
  };
  ASSERT_TRUE(BoxesOverlap(box(2), box(23), 0.001));  // Still overlapping, parts 0 and 1.
  EXPECT_FALSE(FindFoldCollision(ribbon, 0.001).has_value());
}

TEST(FoldCollision, OverlapsWithinAPartAreAllowed) {
  // A tight spiral of left folds inside one 60-segment part crosses itself.
  std::string text(60, 'L');
  text[0] = '.';
  const FoldedRibbon ribbon = Fold(text, 60);
  const OrientedBox first{ribbon.segments[0].center, ribbon.segments[0].axes, ribbon.half_extents};
  const OrientedBox ninth{ribbon.segments[8].center, ribbon.segments[8].axes, ribbon.half_extents};
  ASSERT_TRUE(BoxesOverlap(first, ninth, 0.001));  // One full turn later, the same place.
  EXPECT_FALSE(FindFoldCollision(ribbon, 0.001).has_value());
}

TEST(FoldCollision, ReportsTheFirstOverlapInPrintOrder) {
  // Spiral of left folds everywhere but at boundaries: many pairs overlap; the first is the
  // earliest later segment, paired with its earliest partner.
  std::string text(60, '.');
  for (int p = 1; p < 60; ++p) {
    if (p % 5 != 0) text[p] = 'L';
  }
  const FoldedRibbon ribbon = Fold(text, 5);
  const auto collision = FindFoldCollision(ribbon, 0.001);
  ASSERT_TRUE(collision.has_value());
  const auto box = [&](std::uint32_t s) {
    return OrientedBox{ribbon.segments[s].center, ribbon.segments[s].axes, ribbon.half_extents};
  };
  for (std::uint32_t later = 10; later <= collision->second; ++later) {
    for (std::uint32_t earlier = 0; earlier / 5 + 2 <= later / 5; ++earlier) {
      if (later < collision->second || earlier < collision->first) {
        EXPECT_FALSE(BoxesOverlap(box(earlier), box(later), 0.001))
            << earlier << " and " << later << " overlap before the reported pair";
      }
    }
  }
  EXPECT_TRUE(BoxesOverlap(box(collision->first), box(collision->second), 0.001));
}

// The share of part pairs two or more apart with an overlapping segment pair, box by box.
double BruteForceShare(const FoldedRibbon& ribbon) {
  const std::uint32_t k = ribbon.motor_spacing;
  const auto box = [&](std::uint32_t s) {
    return OrientedBox{ribbon.segments[s].center, ribbon.segments[s].axes, ribbon.half_extents};
  };
  int pairs = 0;
  int overlapping = 0;
  for (std::uint32_t b = 2; b < ribbon.num_parts(); ++b) {
    for (std::uint32_t a = 0; a + 2 <= b; ++a) {
      ++pairs;
      bool any = false;
      for (std::uint32_t i = a * k; i < (a + 1) * k && !any; ++i) {
        for (std::uint32_t j = b * k; j < (b + 1) * k && !any; ++j) {
          any = BoxesOverlap(box(i), box(j), 0.001);
        }
      }
      overlapping += any ? 1 : 0;
    }
  }
  return static_cast<double>(overlapping) / pairs;
}

TEST(OverlappingPartShare, IsZeroForALegalDesignAndWithFewerThanThreeParts) {
  EXPECT_EQ(OverlappingPartShare(Fold(std::string(300, '.'), 10), 0.001), 0.0);
  // Parts 0 and 1 overlap, but neighbours may.
  EXPECT_EQ(OverlappingPartShare(Fold(testing::CrossingPattern(), 30), 0.001), 0.0);
}

TEST(OverlappingPartShare, CountsThePartPairsTheRuleChecks) {
  // Six parts: ten pairs two or more apart, of which the crossing makes some overlap.
  const FoldedRibbon crossing = Fold(testing::CrossingPattern(), 10);
  const double share = OverlappingPartShare(crossing, 0.001);
  EXPECT_GT(share, 0.0);
  EXPECT_EQ(share, BruteForceShare(crossing));
  EXPECT_EQ(share * 10, std::round(share * 10));

  // A spiral overlaps itself all along: most of its 55 pairs.
  std::string text(60, '.');
  for (int p = 1; p < 60; ++p) {
    if (p % 5 != 0) text[p] = 'L';
  }
  const FoldedRibbon spiral = Fold(text, 5);
  EXPECT_EQ(OverlappingPartShare(spiral, 0.001), BruteForceShare(spiral));
  EXPECT_GT(OverlappingPartShare(spiral, 0.001), share);
}

// Every pair of segments of different parts, tested one by one.
std::uint32_t BruteForcePairs(const FoldedRibbon& ribbon) {
  const auto box = [&](std::uint32_t s) {
    return OrientedBox{ribbon.segments[s].center, ribbon.segments[s].axes, ribbon.half_extents};
  };
  std::uint32_t count = 0;
  for (std::uint32_t a = 0; a < ribbon.segments.size(); ++a) {
    for (std::uint32_t b = a + 1; b < ribbon.segments.size(); ++b) {
      if (ribbon.segments[a].part != ribbon.segments[b].part &&
          BoxesOverlap(box(a), box(b), 0.001)) {
        ++count;
      }
    }
  }
  return count;
}

TEST(OverlappingSegmentPairs, CountsPairsOfDifferentPartsNeighboursIncluded) {
  EXPECT_EQ(OverlappingSegmentPairs(Fold(std::string(300, '.'), 10), 0.001), 0u);
  // The crossing's overlap lies within one part at spacing 60, between neighbours at 20.
  EXPECT_EQ(OverlappingSegmentPairs(Fold(testing::CrossingPattern(), 60), 0.001), 0u);
  const FoldedRibbon neighbours = Fold(testing::CrossingPattern(), 20);
  EXPECT_GT(OverlappingSegmentPairs(neighbours, 0.001), 0u);
  EXPECT_EQ(OverlappingSegmentPairs(neighbours, 0.001), BruteForcePairs(neighbours));
  std::string text(60, '.');
  for (int p = 1; p < 60; ++p) {
    if (p % 5 != 0) text[p] = 'L';
  }
  const FoldedRibbon spiral = Fold(text, 5);
  EXPECT_EQ(OverlappingSegmentPairs(spiral, 0.001), BruteForcePairs(spiral));
  EXPECT_GT(OverlappingSegmentPairs(spiral, 0.001), 20u);
}

}  // namespace
}  // namespace ribo
