// Boxes to triangle meshes and the STL and OBJ writers, read back and checked as a printer
// needs them.
#include "worker/export/mesh.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "common/ribbon/geometry.h"
#include "tests/common/test_patterns.h"
#include "tests/worker/mesh_check.h"

namespace ribo {
namespace {

using testing::CheckClosedOutward;
using testing::CheckFacetNormals;
using testing::MeshShell;
using testing::MeshTriangle;

FoldedRibbon Folded(const std::string& text, std::uint32_t spacing) {
  Result<FoldPattern> pattern = ParseFoldPattern(text, spacing);
  EXPECT_TRUE(pattern.ok()) << pattern.error();
  return FoldRibbon(pattern.ok() ? *pattern : FoldPattern{}, spacing, FoldingConfig{});
}

// A pattern with every kind of fold, in every part.
const std::string kAllFolds = testing::PatternWith(
    40, {{3, 'U'}, {6, 'L'}, {12, 'D'}, {15, 'R'}, {23, 'U'}, {24, 'L'}, {31, 'R'}, {35, 'D'}});

std::vector<MeshTriangle> StlTriangles(const TriangleMesh& mesh) {
  std::string header;
  std::vector<MeshTriangle> triangles;
  const auto problem = testing::ParseBinaryStl(BinaryStl(mesh, "test"), &header, &triangles);
  EXPECT_EQ(problem, std::nullopt);
  return triangles;
}

PartBox Box(const Eigen::Matrix3d& axes) {
  PartBox box;
  box.center = Eigen::Vector3d(1.0, -2.0, 0.5);
  box.axes = axes;
  box.half_extents = Eigen::Vector3d(0.25, 0.2, 0.05);
  return box;
}

TEST(Mesh, BoxIsAClosedOutwardShellWithTheBoxVolume) {
  const Eigen::Matrix3d turned =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const TriangleMesh mesh = BoxesToMesh({Box(turned)}, 1.0);
  ASSERT_EQ(mesh.vertices.size(), kVerticesPerBox);
  ASSERT_EQ(mesh.triangles.size(), kTrianglesPerBox);
  const std::vector<MeshTriangle> triangles = StlTriangles(mesh);
  EXPECT_EQ(CheckClosedOutward(triangles), std::nullopt);
  EXPECT_EQ(CheckFacetNormals(triangles), std::nullopt);
  EXPECT_NEAR(testing::SignedVolume(triangles), 0.5 * 0.4 * 0.1, 1e-7);
}

TEST(Mesh, MirroredFrameStillPointsOutward) {
  Eigen::Matrix3d mirrored = Eigen::Matrix3d::Identity();
  mirrored(2, 2) = -1;
  const std::vector<MeshTriangle> triangles = StlTriangles(BoxesToMesh({Box(mirrored)}, 1.0));
  EXPECT_EQ(CheckClosedOutward(triangles), std::nullopt);
  EXPECT_EQ(CheckFacetNormals(triangles), std::nullopt);
}

TEST(Mesh, FoldedRibbonShellsAreClosedAndCoverEverySegment) {
  const FoldedRibbon ribbon = Folded(kAllFolds, 10);
  const double segment_volume = 8 * ribbon.half_extents.prod();
  for (const BoxPlan plan : {BoxPlan::kOnePerSegment, BoxPlan::kStraightRunsMerged}) {
    const std::vector<PartBox> boxes = PlanBoxes(ribbon, plan);
    const TriangleMesh mesh = BoxesToMesh(boxes, 1.0);
    ASSERT_EQ(mesh.shells.size(), boxes.size());
    const std::vector<MeshShell> shells =
        testing::SplitShells(StlTriangles(mesh), kTrianglesPerBox);
    ASSERT_EQ(shells.size(), boxes.size());
    double volume = 0;
    std::uint32_t next_segment = 0;
    for (std::size_t s = 0; s < shells.size(); ++s) {
      EXPECT_EQ(CheckClosedOutward(shells[s]), std::nullopt) << "shell " << s;
      EXPECT_EQ(CheckFacetNormals(shells[s]), std::nullopt) << "shell " << s;
      EXPECT_EQ(mesh.shells[s].first_segment, next_segment);
      next_segment = mesh.shells[s].last_segment + 1;
      const double segments = mesh.shells[s].last_segment - mesh.shells[s].first_segment + 1;
      EXPECT_NEAR(testing::SignedVolume(shells[s]), segments * segment_volume, 1e-6);
      volume += testing::SignedVolume(shells[s]);
    }
    EXPECT_EQ(next_segment, 40U);
    EXPECT_NEAR(volume, 40 * segment_volume, 1e-5);
  }
  // Merging straight runs leaves fewer shells (and so fewer overlaps) than segments.
  EXPECT_LT(PlanBoxes(ribbon, BoxPlan::kStraightRunsMerged).size(), 40U);
}

TEST(Mesh, CornersAreTheSegmentCorners) {
  const FoldedRibbon ribbon = Folded(kAllFolds, 10);
  const TriangleMesh mesh = BoxesToMesh(PlanBoxes(ribbon, BoxPlan::kOnePerSegment), 1.0);
  for (std::size_t s = 0; s < ribbon.segments.size(); ++s) {
    const SegmentBox& segment = ribbon.segments[s];
    // Corner 7 is at +f +l +n, corner 0 at -f -l -n.
    EXPECT_TRUE(mesh.vertices[8 * s + 7].isApprox(
        segment.center + segment.axes * ribbon.half_extents, 1e-12));
    EXPECT_TRUE(
        mesh.vertices[8 * s].isApprox(segment.center - segment.axes * ribbon.half_extents, 1e-12));
  }
}

TEST(Mesh, MillimetresScaleEveryCoordinateBy1000) {
  const std::vector<PartBox> boxes = PlanBoxes(Folded(kAllFolds, 10), BoxPlan::kOnePerSegment);
  const TriangleMesh metres = BoxesToMesh(boxes, 1.0);
  const TriangleMesh millimetres = BoxesToMesh(boxes, 1000.0);
  ASSERT_EQ(metres.vertices.size(), millimetres.vertices.size());
  for (std::size_t v = 0; v < metres.vertices.size(); ++v) {
    EXPECT_EQ(millimetres.vertices[v], 1000.0 * metres.vertices[v]);
  }
  EXPECT_EQ(metres.triangles, millimetres.triangles);
}

TEST(Mesh, BinaryStlLayout) {
  const TriangleMesh mesh = BoxesToMesh({Box(Eigen::Matrix3d::Identity())}, 1.0);
  const std::string stl = BinaryStl(mesh, "ribo robot, units m");
  ASSERT_EQ(stl.size(), 84U + 50U * 12U);
  // Readers take a header starting with "solid" for ASCII STL.
  EXPECT_EQ(stl.substr(0, 19), "ribo robot, units m");
  EXPECT_EQ(stl.substr(19, 61), std::string(61, ' '));
  EXPECT_EQ(static_cast<unsigned char>(stl[80]), 12);
  EXPECT_EQ(stl.substr(81, 3), std::string(3, '\0'));
  // A long header is cut at 80 bytes.
  EXPECT_EQ(BinaryStl(mesh, std::string(100, 'x')).size(), stl.size());
}

TEST(Mesh, ObjHasOneObjectPerBoxAndExactCoordinates) {
  const std::vector<PartBox> boxes = PlanBoxes(Folded(kAllFolds, 10), BoxPlan::kStraightRunsMerged);
  const TriangleMesh mesh = BoxesToMesh(boxes, 1000.0);
  const std::string obj = ObjText(mesh, "units mm");
  EXPECT_THAT(obj, ::testing::StartsWith("# units mm\no box0_segments_0_2\n"));
  std::vector<MeshShell> shells;
  ASSERT_EQ(testing::ParseObj(obj, &shells), std::nullopt);
  ASSERT_EQ(shells.size(), boxes.size());
  for (std::size_t s = 0; s < shells.size(); ++s) {
    EXPECT_EQ(CheckClosedOutward(shells[s]), std::nullopt) << "shell " << s;
    for (std::size_t t = 0; t < kTrianglesPerBox; ++t) {
      for (std::size_t k = 0; k < 3; ++k) {
        // Shortest round-trip text: the very same doubles come back.
        EXPECT_EQ(shells[s][t].v[k], mesh.vertices[mesh.triangles[12 * s + t][k]]);
      }
    }
  }
}

// The checker itself: it must catch what a broken writer would produce.
TEST(Mesh, TerrainShellsAreClosedSolidsUnderTheRobot) {
  TerrainConfig rough;
  rough.kind = TerrainKind::kRough;
  rough.rough_cell_m = 1.0;
  rough.rough_size_m = 4.0;  // 5 x 5 samples.
  rough.rough_amplitude_m = 0.3;
  TerrainConfig steps;
  steps.kind = TerrainKind::kSteps;
  steps.step_count = 4;
  for (const TerrainConfig& config : {rough, steps}) {
    const Terrain terrain(config);
    TriangleMesh mesh = BoxesToMesh({Box(Eigen::Matrix3d::Identity())}, 1.0);
    AddTerrainToMesh(terrain, -1, 2.5, -1, 1, /*margin_m=*/1.0, /*base_m=*/0.1, 1.0, &mesh);
    // ROUGH: one solid; STEPS: the blocks that start before x = 3.5 (steps at 1, 2, 3).
    ASSERT_EQ(mesh.shells.size(), config.kind == TerrainKind::kRough ? 2u : 4u);
    std::vector<MeshShell> shells;
    ASSERT_EQ(testing::ParseObj(ObjText(mesh, "terrain"), &shells), std::nullopt);
    ASSERT_EQ(shells.size(), mesh.shells.size());
    for (std::size_t s = 1; s < shells.size(); ++s) {
      EXPECT_TRUE(mesh.shells[s].terrain);
      EXPECT_EQ(CheckClosedOutward(shells[s]), std::nullopt) << "shell " << s;
    }
    if (config.kind == TerrainKind::kRough) {
      // 2 triangles a cell on top and below, 2 a boundary edge on the walls.
      EXPECT_EQ(mesh.shells[1].triangle_count, 4u * 16 + 2 * 16);
      // Its volume: the mean height of the heightfield's prisms over 16 m^2, plus the base.
      EXPECT_GT(testing::SignedVolume(shells[1]), 16 * 0.1);
      EXPECT_LT(testing::SignedVolume(shells[1]), 16 * 0.4);
    } else {
      // The second step: 2 m to 3 m along x, 4 m across (the robot's 2 and 1 m either side).
      EXPECT_NEAR(testing::SignedVolume(shells[2]), 1.0 * 4.0 * (0.1 + 0.1), 1e-9);
    }
    EXPECT_THAT(ObjText(mesh, "t"), ::testing::HasSubstr("\no terrain1\n"));
  }
}

TEST(MeshCheck, CatchesFlippedMissingAndMisnormalledTriangles) {
  std::vector<MeshTriangle> triangles =
      StlTriangles(BoxesToMesh({Box(Eigen::Matrix3d::Identity())}, 1.0));
  ASSERT_EQ(CheckClosedOutward(triangles), std::nullopt);

  std::vector<MeshTriangle> flipped = triangles;
  std::swap(flipped[3].v[1], flipped[3].v[2]);
  EXPECT_NE(CheckClosedOutward(flipped), std::nullopt);
  EXPECT_NE(CheckFacetNormals(flipped), std::nullopt);

  std::vector<MeshTriangle> open = triangles;
  open.pop_back();
  EXPECT_THAT(CheckClosedOutward(open).value_or(""), ::testing::HasSubstr("open"));

  std::vector<MeshTriangle> inside_out = triangles;
  for (MeshTriangle& t : inside_out) std::swap(t.v[1], t.v[2]);
  EXPECT_THAT(CheckClosedOutward(inside_out).value_or(""), ::testing::HasSubstr("inward"));

  std::vector<MeshTriangle> normal = triangles;
  normal[0].normal = -normal[0].normal;
  EXPECT_NE(CheckFacetNormals(normal), std::nullopt);
}

}  // namespace
}  // namespace ribo
