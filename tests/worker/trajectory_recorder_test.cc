// Recording a simulation for replays: the observer changes nothing, the frames fall on the grid,
// and the bodies, boxes and motors describe the robot that moved.
#include "worker/replay/trajectory_recorder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "tests/common/test_patterns.h"
#include "worker/job/evaluate_job.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;

// 60 segments, a motor every 10, folds in most parts: six bodies that move.
const std::string kWalker =
    testing::PatternWith(60, {{3, 'U'}, {7, 'D'}, {15, 'L'}, {25, 'U'}, {33, 'R'}, {45, 'D'}});

pb::EvaluationJob Job(const std::string& pattern, std::uint32_t spacing, std::uint32_t steps,
                      pb::SimulationEngine engine = pb::FAST) {
  pb::EvaluationJob job;
  job.set_fold_pattern(pattern);
  job.mutable_ribbon()->set_segments(static_cast<std::uint32_t>(pattern.size()));
  job.mutable_ribbon()->set_motor_spacing(spacing);
  job.mutable_simulation()->set_steps(steps);
  job.mutable_simulation()->set_engine(engine);
  return job;
}

pb::Trajectory Replay(const pb::EvaluationJob& job, std::uint32_t every) {
  TrajectoryRecorder recorder(every);
  const pb::EvaluationResult result = EvaluateJob(job, &recorder);
  return std::move(recorder).Finish(result, job.simulation().time_step_s());
}

Eigen::Vector3d Vec(const google::protobuf::RepeatedField<double>& v, int at = 0) {
  return {v[at], v[at + 1], v[at + 2]};
}

// Body b's pose in `frame`: a point in the body's frame to the world.
Eigen::Vector3d ToWorld(const pb::TrajectoryFrame& frame, int b, const Eigen::Vector3d& local) {
  const auto& p = frame.poses();
  const Eigen::Quaterniond q(p[7 * b + 3], p[7 * b + 4], p[7 * b + 5], p[7 * b + 6]);
  return q * local + Vec(p, 7 * b);
}

class Recorder : public ::testing::TestWithParam<pb::SimulationEngine> {};

INSTANTIATE_TEST_SUITE_P(Engines, Recorder, ::testing::Values(pb::FAST, pb::REFERENCE),
                         [](const auto& engine) {
                           return pb::SimulationEngine_Name(engine.param);
                         });

TEST_P(Recorder, WatchingChangesNothing) {
  const pb::EvaluationJob job = Job(kWalker, 10, 300, GetParam());
  pb::EvaluationResult plain = EvaluateJob(job);
  pb::EvaluationResult watched = Replay(job, 1).result();
  ASSERT_EQ(plain.status(), pb::OK);
  EXPECT_EQ(plain.fitness(), watched.fitness());  // Bit for bit.
  plain.clear_compute_time_s();
  watched.clear_compute_time_s();
  EXPECT_EQ(plain.SerializeAsString(), watched.SerializeAsString());
}

TEST_P(Recorder, FramesAtStepZeroEveryNthStepAndTheLast) {
  const pb::Trajectory trajectory = Replay(Job(kWalker, 10, 23, GetParam()), 5);
  std::vector<std::uint32_t> steps;
  for (const pb::TrajectoryFrame& frame : trajectory.frames()) {
    steps.push_back(frame.step());
    EXPECT_EQ(frame.poses_size(), 7 * 6);
  }
  EXPECT_THAT(steps, ::testing::ElementsAre(0, 5, 10, 15, 20, 23));
  EXPECT_EQ(trajectory.every_steps(), 5U);
  EXPECT_EQ(trajectory.time_step_s(), 0.01);
  EXPECT_EQ(trajectory.bodies_size(), 6);
  EXPECT_EQ(trajectory.motors_size(), 5);
}

TEST_P(Recorder, LastStepOnTheGridIsRecordedOnce) {
  const pb::Trajectory trajectory = Replay(Job(kWalker, 10, 20, GetParam()), 10);
  ASSERT_EQ(trajectory.frames_size(), 3);
  EXPECT_EQ(trajectory.frames(2).step(), 20U);
}

TEST_P(Recorder, BoxesAreTheEnginesGeomsAndSitWhereTheSegmentsWereFolded) {
  const pb::Trajectory trajectory = Replay(Job(kWalker, 10, 10, GetParam()), 5);
  const FoldingConfig folding;
  const FoldedRibbon ribbon = FoldRibbon(*ParseFoldPattern(kWalker, 10), 10, folding);
  const std::vector<PartBox> plan = PlanBoxes(
      ribbon, GetParam() == pb::FAST ? BoxPlan::kStraightRunsMerged : BoxPlan::kOnePerSegment);
  const pb::TrajectoryFrame& start = trajectory.frames(0);
  std::size_t next = 0;
  double lift = 0;
  for (int b = 0; b < trajectory.bodies_size(); ++b) {
    for (const pb::TrajectoryBox& box : trajectory.bodies(b).boxes()) {
      ASSERT_LT(next, plan.size());
      const PartBox& planned = plan[next++];
      EXPECT_EQ(planned.part, static_cast<std::uint32_t>(b));
      EXPECT_EQ(box.first_segment(), planned.first_segment);
      EXPECT_EQ(box.last_segment(), planned.last_segment);
      EXPECT_TRUE(Vec(box.size()).isApprox(2 * planned.half_extents));
      ASSERT_EQ(box.rotation_size(), 9);
      for (int i = 0; i < 9; ++i) EXPECT_EQ(box.rotation(i), planned.axes(i / 3, i % 3));
      // At the start every box is where it was folded, lifted to the drop height.
      const Eigen::Vector3d shift = ToWorld(start, b, Vec(box.center())) - planned.center;
      EXPECT_NEAR(shift.x(), 0, 1e-12);
      EXPECT_NEAR(shift.y(), 0, 1e-12);
      if (next == 1) lift = shift.z();
      EXPECT_NEAR(shift.z(), lift, 1e-12);
    }
  }
  EXPECT_EQ(next, plan.size());
  EXPECT_GT(lift, 0);
}

// The two anchors of a hinge, each carried by its own body's pose, stay together while the
// robot moves: the poses, the quaternion order and the body frames agree. ODE's joints are soft
// here (ERP 0.1 and CFM 1e-4 on parts of a few grams): the anchors drift apart by up to about
// 3 cm (measured); the conjugate quaternion or a wrong frame puts them metres apart.
TEST_P(Recorder, HingeAnchorsStayTogetherInEveryFrame) {
  const pb::Trajectory trajectory = Replay(Job(kWalker, 10, 300, GetParam()), 20);
  ASSERT_EQ(trajectory.result().status(), pb::OK);
  double largest_turn = 0;
  for (const pb::TrajectoryFrame& frame : trajectory.frames()) {
    for (const pb::TrajectoryMotor& motor : trajectory.motors()) {
      const auto a = static_cast<int>(motor.first_body());
      const auto b = static_cast<int>(motor.second_body());
      EXPECT_EQ(b, a + 1);
      const Eigen::Vector3d first = ToWorld(frame, a, Vec(motor.first_anchor()));
      const Eigen::Vector3d second = ToWorld(frame, b, Vec(motor.second_anchor()));
      EXPECT_LT((first - second).norm(), 0.05) << "step " << frame.step() << ", body " << a;
    }
    largest_turn = std::max(largest_turn, 2 * std::acos(std::min(1.0, std::abs(frame.poses(3)))));
  }
  EXPECT_GT(largest_turn, 0.5);  // The first body did turn (radians), so the check means something.
}

TEST_P(Recorder, FoldCollisionShowsTheBodiesAtTheStartOnly) {
  const pb::Trajectory trajectory = Replay(Job(testing::CrossingPattern(), 10, 100, GetParam()), 5);
  EXPECT_EQ(trajectory.result().status(), pb::FOLD_COLLISION);
  ASSERT_EQ(trajectory.frames_size(), 1);
  EXPECT_EQ(trajectory.frames(0).step(), 0U);
  EXPECT_EQ(trajectory.frames(0).poses_size(), 7 * 6);
  EXPECT_EQ(trajectory.bodies_size(), 6);
}

TEST(Recorder, InvalidInputRecordsNothing) {
  const pb::Trajectory trajectory = Replay(Job("..........L.........", 10, 10), 5);
  EXPECT_EQ(trajectory.result().status(), pb::INVALID_INPUT);
  EXPECT_EQ(trajectory.frames_size(), 0);
  EXPECT_EQ(trajectory.bodies_size(), 0);
}

}  // namespace
}  // namespace ribo
