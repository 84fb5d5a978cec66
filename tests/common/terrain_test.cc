// Terrain heights and the tasks (docs/model.md "Terrain and task").
#include "common/sim/terrain.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace ribo {
namespace {

using ::testing::HasSubstr;

TerrainConfig Rough() {
  TerrainConfig c;
  c.kind = TerrainKind::kRough;
  c.rough_cell_m = 0.5;
  c.rough_amplitude_m = 0.2;
  c.rough_size_m = 10.0;
  c.rough_seed = 7;
  return c;
}

TEST(Terrain, FlatIsThePlane) {
  const Terrain flat{TerrainConfig{}};
  EXPECT_EQ(flat.MaxHeightIn(-100, 100, -100, 100), 0.0);
  EXPECT_TRUE(flat.heights().empty());
  EXPECT_TRUE(flat.steps().empty());
}

TEST(Terrain, RoughHeightsComeFromTheSeedAndStayInTheBand) {
  const Terrain a{Rough()};
  EXPECT_EQ(a.samples_per_side(), 21u);  // 10 m in cells of 0.5 m: 20 cells, 21 samples.
  ASSERT_EQ(a.heights().size(), 21u * 21u);
  for (double h : a.heights()) {
    EXPECT_GE(h, 0.0);
    EXPECT_LT(h, 0.2);
  }
  EXPECT_EQ(Terrain{Rough()}.heights(), a.heights());  // Every robot meets the same ground.
  TerrainConfig other = Rough();
  other.rough_seed = 8;
  EXPECT_NE(Terrain{other}.heights(), a.heights());
}

TEST(Terrain, TheHighestPointOverARectangleBoundsItsCells) {
  const Terrain t{Rough()};
  const std::uint32_t n = t.samples_per_side();
  // Over one sample's position exactly: at least that sample.
  const auto at = [&](std::uint32_t i, std::uint32_t j) { return t.heights()[j * n + i]; };
  EXPECT_GE(t.MaxHeightIn(-5.0 + 3 * 0.5, -5.0 + 3 * 0.5, -5.0 + 4 * 0.5, -5.0 + 4 * 0.5),
            at(3, 4));
  // Inside one cell: the largest of its four corners.
  const double inside = t.MaxHeightIn(-3.9, -3.7, 2.1, 2.3);  // Cell (2, 14).
  EXPECT_EQ(inside, std::max({at(2, 14), at(3, 14), at(2, 15), at(3, 15)}));
  // The whole field: its largest sample; outside it, the plane.
  EXPECT_EQ(t.MaxHeightIn(-50, 50, -50, 50),
            *std::max_element(t.heights().begin(), t.heights().end()));
  EXPECT_EQ(t.MaxHeightIn(6, 7, 0, 1), 0.0);
}

TEST(Terrain, StepsRiseAlongXFromOneTreadAhead) {
  TerrainConfig c;
  c.kind = TerrainKind::kSteps;
  c.step_rise_m = 0.1;
  c.step_tread_m = 2.0;
  c.step_count = 3;
  const Terrain t{c};
  ASSERT_EQ(t.steps().size(), 3u);
  EXPECT_EQ(t.steps()[0].x_begin, 2.0);
  EXPECT_EQ(t.steps()[0].x_end, 4.0);
  EXPECT_DOUBLE_EQ(t.steps()[2].top, 0.3);
  EXPECT_GT(t.steps()[2].x_end, 1000.0);  // The top step goes on.
  EXPECT_EQ(t.MaxHeightIn(-1, 1.9, -5, 5), 0.0);
  EXPECT_DOUBLE_EQ(t.MaxHeightIn(-1, 2.5, -5, 5), 0.1);
  EXPECT_DOUBLE_EQ(t.MaxHeightIn(5, 50, -5, 5), 0.3);
}

TEST(Task, DistanceIsEquationOneAndDirectedCountsOnlyPlusX) {
  const Eigen::Vector3d start(1, 1, 0.5);
  const Eigen::Vector3d end(-2, 5, 0.2);  // 3 back along x, 4 across, 0.3 down.
  EXPECT_DOUBLE_EQ(TaskFitness(Task::kDistance, start, end), 5.0 - 0.3);
  EXPECT_DOUBLE_EQ(TaskFitness(Task::kDirected, start, end), -3.0 - 0.3);
  EXPECT_DOUBLE_EQ(TaskFitness(Task::kDirected, end, start), 3.0 - 0.3);
}

TEST(Terrain, ValidationNamesTheField) {
  TerrainConfig c = Rough();
  c.rough_cell_m = 0;
  EXPECT_THAT(ValidateTerrain(c).error(), HasSubstr("rough_cell_m"));
  c = Rough();
  c.rough_cell_m = 0.001;  // 10,000 cells a side.
  EXPECT_THAT(ValidateTerrain(c).error(), HasSubstr("cells a side"));
  TerrainConfig steps;
  steps.kind = TerrainKind::kSteps;
  steps.step_count = 0;
  EXPECT_THAT(ValidateTerrain(steps).error(), HasSubstr("step_count"));
  steps.step_count = 3;
  steps.step_tread_m = -1;
  EXPECT_THAT(ValidateTerrain(steps).error(), HasSubstr("step_tread_m"));
  // Fields of another kind are not checked: flat ground ignores them.
  TerrainConfig flat;
  flat.rough_cell_m = -1;
  EXPECT_TRUE(ValidateTerrain(flat).ok());
}

}  // namespace
}  // namespace ribo
