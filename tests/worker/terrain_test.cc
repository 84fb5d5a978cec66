// The terrain in ODE (docs/model.md "Terrain and task"): the heightfield where the terrain's
// heights say, robots dropped onto it and walking on it with both engines, and the tasks.
#include <gtest/gtest.h>

#include "worker/sim/evaluate.h"
#include "worker/sim/ode_terrain.h"

namespace ribo {
namespace {

TerrainConfig Rough(double amplitude = 0.2) {
  TerrainConfig c;
  c.kind = TerrainKind::kRough;
  c.rough_cell_m = 0.5;
  c.rough_amplitude_m = amplitude;
  c.rough_size_m = 10.0;
  c.rough_seed = 7;
  return c;
}

int ContactsWithBoxAt(dGeomID scenery, double x, double y, double z) {
  const dGeomID probe = dCreateBox(nullptr, 0.004, 0.004, 0.004);
  dGeomSetPosition(probe, x, y, z);
  dReal bounds[6];
  dGeomGetAABB(probe, bounds);  // As the simulation does before it collides: fresh bounds.
  dContactGeom contacts[4];
  const int n = dCollide(probe, scenery, 4, contacts, sizeof(dContactGeom));
  dGeomDestroy(probe);
  return n;
}

TEST(OdeTerrain, TheHeightfieldStandsWhereTheTerrainsSamplesSay) {
  OdeScene scene(/*with_space=*/false);
  const Terrain terrain{Rough()};
  const OdeTerrain ode(scene, terrain);
  std::vector<dGeomID> near;
  ode.Near({-1, 1, -1, 1, -1, 0}, &near);
  ASSERT_EQ(near.size(), 1u);
  const std::uint32_t n = terrain.samples_per_side();
  const double h0 = -static_cast<double>(n - 1) * 0.5 / 2;
  int checked = 0;
  for (std::uint32_t j = 1; j + 1 < n; ++j) {
    for (std::uint32_t i = 1; i + 1 < n; ++i) {
      const double x = h0 + i * 0.5;
      const double y = h0 + j * 0.5;
      const double h = terrain.heights()[j * n + i];
      EXPECT_GT(ContactsWithBoxAt(near[0], x, y, h - 0.001), 0) << i << ", " << j;
      EXPECT_EQ(ContactsWithBoxAt(near[0], x, y, h + 0.01), 0) << i << ", " << j;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 19 * 19);
  // A box far above the highest sample is not near the heightfield.
  near.clear();
  ode.Near({-1, 1, -1, 1, 0.25, 0.3}, &near);
  EXPECT_TRUE(near.empty());
}

TEST(OdeTerrain, StepsAreNearOnlyWhereTheyReach) {
  OdeScene scene(/*with_space=*/false);
  TerrainConfig c;
  c.kind = TerrainKind::kSteps;
  c.step_rise_m = 0.1;
  c.step_tread_m = 1.0;
  c.step_count = 5;
  const Terrain terrain{c};
  const OdeTerrain ode(scene, terrain);
  std::vector<dGeomID> near;
  ode.Near({-2, 0.5, -1, 1, 0, 0.1}, &near);
  EXPECT_TRUE(near.empty());  // Before the first riser.
  ode.Near({2.5, 3.5, -1, 1, 0.15, 0.4}, &near);
  EXPECT_EQ(near.size(), 2u);  // Steps 2 and 3 (tops 0.2 and 0.3) reach its bottom; 4 is beyond.
  EXPECT_GT(ContactsWithBoxAt(near[0], 2.5, 0, 0.19), 0);
  EXPECT_EQ(ContactsWithBoxAt(near[0], 2.5, 0, 0.21), 0);
}

EvaluationRequest Straight(std::uint32_t spacing, TerrainConfig terrain, SimulationEngine engine) {
  EvaluationRequest request;
  request.robot = FoldPattern(60, Fold::kNone);
  request.layout.segments = 60;
  request.layout.motor_spacing = spacing;
  request.physics.steps = 300;
  request.physics.terrain = terrain;
  request.physics.engine = engine;
  return request;
}

class OnTerrain : public ::testing::TestWithParam<SimulationEngine> {};

TEST_P(OnTerrain, ARobotRestsOnTheBumpsAndWalksTheSameEveryTime) {
  // Without torque the straight ribbon lies where it falls: on the plane its centre ends half a
  // thickness up, on the bumps higher.
  EvaluationRequest lying = Straight(30, TerrainConfig{}, GetParam());
  lying.physics.max_torque_n_m = 0;
  const Evaluation flat = Evaluate(lying);
  lying.physics.terrain = Rough(0.3);
  const Evaluation bumps = Evaluate(lying);
  ASSERT_EQ(bumps.status, EvaluationStatus::kOk) << bumps.reason;
  EXPECT_NEAR(flat.end_com.z(), 0.05, 0.01);
  EXPECT_GT(bumps.end_com.z(), 0.1);
  EXPECT_LT(bumps.end_com.z(), 0.4);
  // Walking on them, twice: the same walk bit for bit.
  const EvaluationRequest request = Straight(30, Rough(0.3), GetParam());
  const Evaluation rough = Evaluate(request);
  ASSERT_EQ(rough.status, EvaluationStatus::kOk) << rough.reason;
  const Evaluation again = Evaluate(request);
  EXPECT_EQ(again.fitness, rough.fitness);
  EXPECT_EQ(again.end_com, rough.end_com);
}

TEST_P(OnTerrain, ARobotOnTheStairsIsDroppedOntoThemAndStaysOnThem) {
  TerrainConfig steps;
  steps.kind = TerrainKind::kSteps;
  steps.step_rise_m = 0.05;
  steps.step_tread_m = 1.0;
  steps.step_count = 20;
  const Evaluation e = Evaluate(Straight(10, steps, GetParam()));
  ASSERT_EQ(e.status, EvaluationStatus::kOk) << e.reason;
  // The 30 m ribbon lies across the origin: part of it on the stairs.
  EXPECT_GT(e.start_com.z(), 0.05);
  EXPECT_GT(e.end_com.z(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Engines, OnTerrain,
                         ::testing::Values(SimulationEngine::kFast, SimulationEngine::kReference));

TEST(Task, DirectedScoresTheSameWalkByItsProgressAlongX) {
  EvaluationRequest request = Straight(10, TerrainConfig{}, SimulationEngine::kFast);
  const Evaluation distance = Evaluate(request);
  request.physics.task = Task::kDirected;
  const Evaluation directed = Evaluate(request);
  ASSERT_EQ(directed.status, EvaluationStatus::kOk);
  EXPECT_EQ(directed.end_com, distance.end_com);  // The same walk.
  EXPECT_DOUBLE_EQ(directed.fitness, (directed.end_com.x() - directed.start_com.x()) -
                                         std::fabs(directed.end_com.z() - directed.start_com.z()));
  EXPECT_LE(directed.fitness, distance.fitness);
}

}  // namespace
}  // namespace ribo
