// The turtle-frame placement of segments and motors.
#include "common/ribbon/geometry.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "tests/common/test_patterns.h"

namespace ribo {
namespace {

FoldPattern Parse(const std::string& text, std::uint32_t spacing) {
  Result<FoldPattern> pattern = ParseFoldPattern(text, spacing);
  EXPECT_TRUE(pattern.ok()) << pattern.error();
  return pattern.ok() ? *pattern : FoldPattern{};
}

TEST(Geometry, StraightRibbonLiesFlatAlongX) {
  const FoldedRibbon ribbon = FoldRibbon(Parse(std::string(150, '.'), 10), 10, FoldingConfig{});
  ASSERT_EQ(ribbon.segments.size(), 150u);
  for (std::uint32_t s = 0; s < 150; ++s) {
    const SegmentBox& box = ribbon.segments[s];
    EXPECT_NEAR(box.center.x(), 0.5 * s + 0.25, 1e-12);
    EXPECT_EQ(box.center.y(), 0.0);
    EXPECT_EQ(box.center.z(), 0.0);
    EXPECT_TRUE(box.axes.isIdentity());
    EXPECT_EQ(box.part, s / 10);
  }
  EXPECT_EQ(ribbon.half_extents, Eigen::Vector3d(0.25, 0.2, 0.05));
}

TEST(Geometry, MotorsSitAtEveryKthBoundary) {
  for (std::uint32_t k : {10u, 15u, 30u}) {
    const FoldedRibbon ribbon = FoldRibbon(Parse(std::string(300, '.'), k), k, FoldingConfig{});
    ASSERT_EQ(ribbon.motors.size(), 300 / k - 1) << "spacing " << k;
    EXPECT_EQ(ribbon.motors.size(), MotorCount(300, k));
    for (std::uint32_t j = 0; j < ribbon.motors.size(); ++j) {
      const Motor& motor = ribbon.motors[j];
      EXPECT_EQ(motor.boundary, (j + 1) * k);
      EXPECT_NEAR(motor.anchor.x(), 0.5 * motor.boundary, 1e-12);
      EXPECT_EQ(motor.axis, Eigen::Vector3d::UnitY());
    }
  }
  EXPECT_EQ(MotorCount(60, 30), 1u);
  EXPECT_EQ(MotorCount(150, 10), 14u);
  EXPECT_EQ(MotorCount(300, 30), 9u);
}

TEST(Geometry, EachFoldTurnsTheFeedDirectionBy45Degrees) {
  const double c = std::sqrt(0.5);
  const auto feed_after = [](char fold) {
    const std::string text = testing::PatternWith(10, {{1, fold}});
    return FoldRibbon(Parse(text, 10), 10, FoldingConfig{}).segments[1].axes.col(0).eval();
  };
  EXPECT_TRUE(feed_after('U').isApprox(Eigen::Vector3d(c, 0, c)));
  EXPECT_TRUE(feed_after('D').isApprox(Eigen::Vector3d(c, 0, -c)));
  EXPECT_TRUE(feed_after('L').isApprox(Eigen::Vector3d(c, c, 0)));
  EXPECT_TRUE(feed_after('R').isApprox(Eigen::Vector3d(c, -c, 0)));
}

FoldingConfig Creased() {
  FoldingConfig folding;
  folding.geometry = FoldGeometry::kDiagonalCrease;
  return folding;
}

TEST(Geometry, DiagonalCreasesTurnSidewaysAndOutOfThePlane) {
  // A crease along (f +- l)/sqrt 2 by 45 degrees: f goes to (1 + c)/2 f +- (1 - c)/2 l + s/sqrt 2 n
  // with c = cos 45, s = sin 45; up and down are those of the perpendicular geometry.
  const double c = std::sqrt(0.5);
  const auto frame_after = [](char fold, const FoldingConfig& folding) {
    const std::string text = testing::PatternWith(10, {{1, fold}});
    return FoldRibbon(Parse(text, 10), 10, folding).segments[1].axes;
  };
  const Eigen::Vector3d left((1 + c) / 2, (1 - c) / 2, 0.5);
  const Eigen::Vector3d right((1 + c) / 2, -(1 - c) / 2, 0.5);
  EXPECT_TRUE(frame_after('L', Creased()).col(0).isApprox(left));
  EXPECT_TRUE(frame_after('R', Creased()).col(0).isApprox(right));
  for (char fold : {'U', 'D'}) {
    EXPECT_TRUE(frame_after(fold, Creased()).isApprox(frame_after(fold, FoldingConfig{})));
  }
  // The crease itself is the rotation's axis: it lies in both segments' planes.
  const Eigen::Vector3d crease = Eigen::Vector3d(1, 1, 0).normalized();
  EXPECT_TRUE((frame_after('L', Creased()) * crease).isApprox(crease));
  EXPECT_NEAR(frame_after('L', Creased()).col(2).dot(crease), 0.0, 1e-12);
}

TEST(Geometry, EightEqualFoldsCloseIntoAnOctagonFlatButIntoAHelixCreased) {
  // Eight identical folds turn the frame once around. About an axis perpendicular to the feed
  // the ribbon comes back onto itself; about a diagonal it advances 8 L / sqrt 2 along it.
  std::string text(30, '.');
  for (std::uint32_t p = 1; p <= 8; ++p) text[p] = 'L';
  const FoldPattern pattern = Parse(text, 30);
  const FoldedRibbon flat = FoldRibbon(pattern, 30, FoldingConfig{});
  EXPECT_LT((flat.segments[8].center - flat.segments[0].center).norm(), 1e-12);
  EXPECT_TRUE(flat.segments[8].axes.isApprox(flat.segments[0].axes, 1e-12));
  const FoldedRibbon creased = FoldRibbon(pattern, 30, Creased());
  EXPECT_TRUE(creased.segments[8].axes.isApprox(creased.segments[0].axes, 1e-12));
  const Eigen::Vector3d advance = creased.segments[8].center - creased.segments[0].center;
  EXPECT_NEAR(advance.norm(), 8 * 0.5 / std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(advance.normalized().isApprox(Eigen::Vector3d(1, 1, 0).normalized(), 1e-12));
}

TEST(Geometry, SegmentsStartWhereThePreviousEnded) {
  const FoldedRibbon ribbon =
      FoldRibbon(Parse(testing::PatternWith(30, {{3, 'U'}, {4, 'L'}, {17, 'R'}, {22, 'D'}}), 10),
                 10, FoldingConfig{});
  for (std::size_t s = 1; s < ribbon.segments.size(); ++s) {
    const SegmentBox& a = ribbon.segments[s - 1];
    const SegmentBox& b = ribbon.segments[s];
    const Eigen::Vector3d end_of_a = a.center + a.axes.col(0) * 0.25;
    const Eigen::Vector3d start_of_b = b.center - b.axes.col(0) * 0.25;
    EXPECT_LT((end_of_a - start_of_b).norm(), 1e-12) << "segment " << s;
    EXPECT_TRUE((b.axes.transpose() * b.axes).isIdentity(1e-12));
    EXPECT_NEAR(b.axes.determinant(), 1.0, 1e-12);
  }
}

TEST(Geometry, FourLeftFoldsTurnTheRibbonBack) {
  const FoldedRibbon ribbon =
      FoldRibbon(Parse(testing::CrossingPattern(), 10), 10, FoldingConfig{});
  EXPECT_TRUE(ribbon.segments[15].axes.col(0).isApprox(-Eigen::Vector3d::UnitX()));
  // The return lane is 0.5 (sin 45 + sin 90 + sin 135) = 1.207 m to the left.
  EXPECT_NEAR(ribbon.segments[15].center.y(), 0.5 * (1 + std::sqrt(2.0)), 1e-12);
}

class GeometryMirror : public ::testing::TestWithParam<FoldGeometry> {};

INSTANTIATE_TEST_SUITE_P(BothGeometries, GeometryMirror,
                         ::testing::Values(FoldGeometry::kPerpendicular,
                                           FoldGeometry::kDiagonalCrease));

TEST_P(GeometryMirror, MirroredPatternGivesMirroredGeometry) {
  const std::string text = testing::PatternWith(
      60, {{2, 'L'}, {5, 'U'}, {7, 'R'}, {11, 'L'}, {12, 'D'}, {33, 'R'}, {47, 'L'}});
  const FoldPattern pattern = Parse(text, 10);
  FoldingConfig folding;
  folding.geometry = GetParam();
  const FoldedRibbon a = FoldRibbon(pattern, 10, folding);
  const FoldedRibbon b = FoldRibbon(MirrorLeftRight(pattern), 10, folding);
  const Eigen::Vector3d flip(1, -1, 1);
  // Reflected in the xz plane, the right-handed frame (f, l, n) becomes (M f, -M l, M n): the
  // width axis, and with it every hinge axis, changes sign so that the frame stays right-handed.
  const Eigen::Matrix3d mirror = flip.asDiagonal();
  for (std::size_t s = 0; s < a.segments.size(); ++s) {
    EXPECT_LT((a.segments[s].center.cwiseProduct(flip) - b.segments[s].center).norm(), 1e-12)
        << "segment " << s;
    EXPECT_LT((mirror * a.segments[s].axes * mirror - b.segments[s].axes).norm(), 1e-12)
        << "segment " << s;
  }
  ASSERT_EQ(a.motors.size(), 5u);
  int tilted = 0;  // Hinges whose axis the folds turned away from +y, so the check has teeth.
  for (std::size_t j = 0; j < a.motors.size(); ++j) {
    EXPECT_LT((a.motors[j].anchor.cwiseProduct(flip) - b.motors[j].anchor).norm(), 1e-12);
    EXPECT_LT((-(mirror * a.motors[j].axis) - b.motors[j].axis).norm(), 1e-12) << "motor " << j;
    if (!a.motors[j].axis.isApprox(Eigen::Vector3d::UnitY())) ++tilted;
  }
  EXPECT_GT(tilted, 0);
}

TEST(Geometry, SegmentSizeComesFromTheConfig) {
  FoldingConfig folding;
  folding.segment_length_m = 1.0;
  folding.segment_width_m = 0.2;
  folding.segment_thickness_m = 0.05;
  const FoldedRibbon ribbon = FoldRibbon(Parse(std::string(10, '.'), 10), 10, folding);
  EXPECT_NEAR(ribbon.segments[9].center.x(), 9.5, 1e-12);
  EXPECT_EQ(ribbon.half_extents, Eigen::Vector3d(0.5, 0.1, 0.025));
}

}  // namespace
}  // namespace ribo
