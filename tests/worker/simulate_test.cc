// The ODE model: fitness, actuation, collision modes, statuses and determinism.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "common/ribbon/seed_genome.h"
#include "tests/common/test_patterns.h"
#include "worker/sim/evaluate.h"

namespace ribo {
namespace {

using ::testing::HasSubstr;

EvaluationRequest PatternRequest(const std::string& text, std::uint32_t spacing,
                                 CollisionMode collisions = CollisionMode::kOn,
                                 SimulationEngine engine = SimulationEngine::kFast) {
  EvaluationRequest request;
  request.physics.engine = engine;
  Result<FoldPattern> pattern = ParseFoldPattern(text, spacing);
  EXPECT_TRUE(pattern.ok()) << pattern.error();
  request.robot = pattern.ok() ? *pattern : FoldPattern{};
  request.layout.segments = static_cast<std::uint32_t>(text.size());
  request.layout.motor_spacing = spacing;
  request.layout.collisions = collisions;
  return request;
}

void ExpectSameEvaluation(const Evaluation& a, const Evaluation& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.fitness, b.fitness);  // Bit for bit, not approximately.
  EXPECT_EQ(a.start_com, b.start_com);
  EXPECT_EQ(a.end_com, b.end_com);
  EXPECT_EQ(a.steps_simulated, b.steps_simulated);
  EXPECT_EQ(a.pattern, b.pattern);
}

// Both engines build the same model; every behaviour below holds for each.
class Simulate : public ::testing::TestWithParam<SimulationEngine> {
 protected:
  EvaluationRequest Request(const std::string& text, std::uint32_t spacing,
                            CollisionMode collisions = CollisionMode::kOn) const {
    return PatternRequest(text, spacing, collisions, GetParam());
  }
};

INSTANTIATE_TEST_SUITE_P(Engines, Simulate,
                         ::testing::Values(SimulationEngine::kFast, SimulationEngine::kReference),
                         [](const auto& engine) {
                           return engine.param == SimulationEngine::kFast ? "Fast" : "Reference";
                         });

TEST(WalkingFitness, HorizontalDistanceMinusHeightChange) {
  EXPECT_DOUBLE_EQ(WalkingFitness({0, 0, 1}, {3, 4, 0}), 4.0);
  EXPECT_DOUBLE_EQ(WalkingFitness({1, 1, 0}, {1, 1, 2}), -2.0);
}

TEST_P(Simulate, SingleRigidPartSettlesByTheDropHeight) {
  // 30 segments with a motor every 30: one body, no motor. It starts with its underside 1 cm
  // up and falls flat: F = 0 - 0.01 (hand computed; ERP/CFM penetration is micrometres).
  const Evaluation e = Evaluate(Request(std::string(30, '.'), 30));
  ASSERT_EQ(e.status, EvaluationStatus::kOk) << e.reason;
  EXPECT_EQ(e.motors, 0u);
  EXPECT_EQ(e.steps_simulated, 1500u);
  EXPECT_NEAR(e.start_com.z(), 0.06, 1e-12);  // Drop height + half thickness.
  EXPECT_NEAR(e.start_com.x(), 7.5, 1e-12);
  EXPECT_NEAR(e.end_com.z(), 0.05, 1e-4);
  EXPECT_NEAR(e.fitness, -0.01, 1e-4);
}

TEST_P(Simulate, MotorsMoveTheRobotAndWithoutTorqueItLies) {
  EvaluationRequest request = Request(std::string(60, '.'), 30);
  const Evaluation moving = Evaluate(request);
  ASSERT_EQ(moving.status, EvaluationStatus::kOk);
  // The one hinge folds the halves up to 45 degrees: the centre of mass rises well above 6 cm.
  EXPECT_GT(moving.end_com.z(), 0.3);
  request.physics.max_torque_n_m = 0.0;
  const Evaluation still = Evaluate(request);
  ASSERT_EQ(still.status, EvaluationStatus::kOk);
  EXPECT_NEAR(still.end_com.z(), 0.05, 1e-3);
}

TEST_P(Simulate, FoldCollisionIsAStatusWithFitnessZero) {
  const Evaluation e = Evaluate(Request(testing::CrossingPattern(), 10));
  EXPECT_EQ(e.status, EvaluationStatus::kFoldCollision);
  EXPECT_EQ(e.fitness, 0.0);
  EXPECT_EQ(e.steps_simulated, 0u);
  ASSERT_TRUE(e.collision.has_value());
  EXPECT_EQ(*e.collision, (SegmentPair{2, 23}));
  EXPECT_EQ(e.motors, 5u);
}

TEST_P(Simulate, WithCollisionsOffTheSameDesignSimulates) {
  const Evaluation e = Evaluate(Request(testing::CrossingPattern(), 10, CollisionMode::kOff));
  EXPECT_EQ(e.status, EvaluationStatus::kOk) << e.reason;
  EXPECT_EQ(e.steps_simulated, 1500u);
  EXPECT_NE(e.fitness, 0.0);
}

TEST_P(Simulate, NeighbouringPartsCollideOnlyWithCollisionsOn) {
  // Parts 0 and 1 of this design overlap when folded; with collisions on the contacts push
  // them apart, with collisions off they pass through each other: different motion.
  const Evaluation on = Evaluate(Request(testing::CrossingPattern(), 20));
  const Evaluation off = Evaluate(Request(testing::CrossingPattern(), 20, CollisionMode::kOff));
  ASSERT_EQ(on.status, EvaluationStatus::kOk);
  ASSERT_EQ(off.status, EvaluationStatus::kOk);
  EXPECT_GT((on.end_com - off.end_com).norm(), 0.01);
}

// An evolved 60 x30 design (a champion's pattern of the reproduction): both parts are coils in
// one another's space, so in the folded pose the two parts interpenetrate (neighbours: the fold
// check allows it).
constexpr char kInterpenetratingCoils[] =
    ".DDDDDDDDDDDDDDDDDDDDDDDDDDDDD.DDDDDDDDDDDDDDDDDDDDDDDDDLLLL";

double Travel(const Evaluation& e) {
  return std::hypot(e.end_com.x() - e.start_com.x(), e.end_com.y() - e.start_com.y());
}

TEST_P(Simulate, PartsThatStartInsideEachOtherArePushedApartOnlyUnderFullContacts) {
  // Motors held at the folded angles: a robot whose parts start inside each other travels
  // metres under full contacts (model 2's default), the error correction pushing the pair apart
  // step after step (docs/model.md "Collisions"). Without contacts for those pairs, or with
  // contacts that do not push (the default), it stays where it fell.
  EvaluationRequest held = Request(kInterpenetratingCoils, 30);
  held.physics.amplitude_rad = 0.0;
  EXPECT_EQ(held.physics.part_contacts, PartContacts::kOverlapsUnpushed);
  held.physics.part_contacts = PartContacts::kAllParts;
  const Evaluation full = Evaluate(held);
  ASSERT_EQ(full.status, EvaluationStatus::kOk) << full.reason;
  EXPECT_GT(Travel(full), 2.0);
  for (const PartContacts reading :
       {PartContacts::kOverlapsIgnored, PartContacts::kOverlapsUnpushed,
        PartContacts::kNeighboursIgnored, PartContacts::kGroundOnly}) {
    held.physics.part_contacts = reading;
    const Evaluation e = Evaluate(held);
    ASSERT_EQ(e.status, EvaluationStatus::kOk) << e.reason;
    EXPECT_LT(Travel(e), 0.05) << static_cast<int>(reading);
  }
}

TEST_P(Simulate, ContactsThatDoNotPushStillHoldTheOverlappingParts) {
  // With its motor driven, the coils' parts lock under unpushed contacts (friction holds the
  // pair, as the paper's "may disable individual motors"); with no contacts they swing freely.
  EvaluationRequest driven = Request(kInterpenetratingCoils, 30);
  driven.physics.part_contacts = PartContacts::kOverlapsUnpushed;
  const Evaluation locked = Evaluate(driven);
  driven.physics.part_contacts = PartContacts::kOverlapsIgnored;
  const Evaluation free = Evaluate(driven);
  ASSERT_EQ(locked.status, EvaluationStatus::kOk);
  ASSERT_EQ(free.status, EvaluationStatus::kOk);
  EXPECT_LT(Travel(locked), 0.05);
  EXPECT_GT(std::abs(locked.end_com.z() - free.end_com.z()) + Travel(free), 0.1);
}

TEST_P(Simulate, ARobotWithoutOverlapsIsTheSameUnderEveryOverlapReading) {
  // Parts that touch during the walk but not in the folded pose: part 1 turns back 1.2 m above
  // part 0 and falls onto it. The overlap readings change nothing, bit for bit: full contacts
  // (model 2's default), none for overlapping pairs, or unpushed ones (the default).
  const std::string pattern =
      testing::PatternWith(60, {{31, 'U'}, {32, 'U'}, {33, 'U'}, {34, 'U'}});
  EvaluationRequest request = Request(pattern, 30);
  request.physics.part_contacts = PartContacts::kAllParts;
  const Evaluation full = Evaluate(request);
  ASSERT_EQ(full.status, EvaluationStatus::kOk) << full.reason;
  ASSERT_EQ(full.steps_simulated, request.physics.steps);
  ASSERT_GT(full.part_contacts, 0u);  // Its parts do touch.
  for (const PartContacts reading :
       {PartContacts::kOverlapsIgnored, PartContacts::kOverlapsUnpushed}) {
    EvaluationRequest other = request;
    other.physics.part_contacts = reading;
    ExpectSameEvaluation(full, Evaluate(other));
  }
}

TEST_P(Simulate, PartsThatNeverTouchAreTheSameUnderEveryReading) {
  const EvaluationRequest request = Request(std::string(60, '.'), 10);
  const Evaluation full = Evaluate(request);
  ASSERT_EQ(full.status, EvaluationStatus::kOk) << full.reason;
  ASSERT_EQ(full.part_contacts, 0u);
  for (const PartContacts reading :
       {PartContacts::kOverlapsIgnored, PartContacts::kOverlapsUnpushed,
        PartContacts::kNeighboursIgnored, PartContacts::kGroundOnly}) {
    EvaluationRequest other = request;
    other.physics.part_contacts = reading;
    ExpectSameEvaluation(full, Evaluate(other));
  }
}

TEST_P(Simulate, RobustFitnessIsTheMeanOverSolverSeeds) {
  EvaluationRequest request = Request(kInterpenetratingCoils, 30);
  request.physics.part_contacts = PartContacts::kOverlapsIgnored;
  double sum = 0.0;
  for (std::uint32_t seed = 3; seed < 6; ++seed) {
    request.physics.ode_seed = seed;
    sum += Evaluate(request).fitness;
  }
  request.physics.ode_seed = 3;
  const Evaluation first = Evaluate(request);
  request.physics.solver_seeds = 3;
  const Evaluation robust = Evaluate(request);
  ASSERT_EQ(robust.status, EvaluationStatus::kOk) << robust.reason;
  EXPECT_DOUBLE_EQ(robust.fitness, sum / 3);
  // The path is the first seed's.
  EXPECT_EQ(robust.end_com, first.end_com);
}

TEST_P(Simulate, RunawayPositionIsUnstableWithFitnessZero) {
  EvaluationRequest request = Request(std::string(60, '.'), 30);
  request.physics.instability_limit_m = 1.0;  // The ribbon is 30 m long: beyond it at once.
  const Evaluation e = Evaluate(request);
  EXPECT_EQ(e.status, EvaluationStatus::kUnstable);
  EXPECT_EQ(e.fitness, 0.0);
  EXPECT_EQ(e.steps_simulated, 1u);
}

TEST_P(Simulate, InfinitePositionIsUnstableWithFitnessZero) {
  // No finite limit would stop this run: the largest double is the limit, and a time step of
  // 1e200 s sends the ribbon to z = -inf in one step. Fitness must be 0, not -inf or NaN.
  EvaluationRequest request = Request(std::string(60, '.'), 30);
  request.physics.time_step_s = 1e200;
  request.physics.instability_limit_m = std::numeric_limits<double>::max();
  const Evaluation e = Evaluate(request);
  EXPECT_EQ(e.status, EvaluationStatus::kUnstable);
  EXPECT_EQ(e.fitness, 0.0);
  EXPECT_EQ(e.steps_simulated, 1u);
  EXPECT_TRUE(std::isinf(e.end_com.z())) << e.end_com.transpose();
}

TEST_P(Simulate, NumbersThatBreakOdeAreUnstableNotAnAbortAndLeaveNoTrace) {
  // ODE fails its own checks on these and would abort the process: an infinite CFM breaks the
  // quaternion normalisation inside the first step, an infinite mass the body's mass check while
  // the robot is built.
  const EvaluationRequest normal = Request(testing::CrossingPattern(), 10, CollisionMode::kOff);
  const Evaluation before = Evaluate(normal);
  ASSERT_EQ(before.status, EvaluationStatus::kOk);
  EvaluationRequest soft = normal;
  soft.physics.cfm = 1e308;
  EvaluationRequest heavy = normal;
  heavy.physics.density_kg_per_m3 = 1e308;
  for (const EvaluationRequest& request : {soft, heavy}) {
    const Evaluation e = Evaluate(request);
    EXPECT_EQ(e.status, EvaluationStatus::kUnstable);
    EXPECT_EQ(e.fitness, 0.0);
    EXPECT_NE(e.reason.find("ODE error"), std::string::npos) << e.reason;
    EXPECT_EQ(e.steps_simulated, 0u) << e.reason;
  }
  // ODE's state is whole again: the same robot gives the same result bit for bit.
  ExpectSameEvaluation(before, Evaluate(normal));
}

TEST_P(Simulate, SameRequestSameResultBitForBit) {
  const EvaluationRequest a = Request(testing::CrossingPattern(), 10, CollisionMode::kOff);
  const Evaluation first = Evaluate(a);
  // Another robot in between: ODE's process-wide random state must not leak between runs.
  (void)Evaluate(Request(testing::CrossingPattern(), 20));
  ExpectSameEvaluation(first, Evaluate(a));
}

// Says stop at the `stop_at`-th phase it is told of (0: the build), and records every phase.
class StopAfter : public PhaseObserver {
 public:
  explicit StopAfter(std::size_t stop_at) : stop_at_(stop_at) {}
  PhaseVerdict Enter(SimulationPhase phase) override {
    phases.push_back(phase);
    return phases.size() > stop_at_ ? PhaseVerdict::kStop : PhaseVerdict::kGoOn;
  }
  std::vector<SimulationPhase> phases;

 private:
  std::size_t stop_at_;
};

TEST_P(Simulate, AnObserverThatGoesOnChangesNothing) {
  const EvaluationRequest request = Request(testing::CrossingPattern(), 10, CollisionMode::kOff);
  StopAfter never(std::numeric_limits<std::size_t>::max());
  const Evaluation watched = Evaluate(request, &never);
  ASSERT_EQ(watched.status, EvaluationStatus::kOk) << watched.reason;
  ExpectSameEvaluation(Evaluate(request), watched);
  // Build, then collide and step for each step, then done.
  EXPECT_EQ(never.phases.size(), 2 + 2 * std::size_t{request.physics.steps});
  EXPECT_EQ(never.phases.back(), SimulationPhase::kDone);
}

TEST_P(Simulate, AnObserverThatSaysStopAbandonsTheSimulation) {
  const EvaluationRequest request = Request(testing::CrossingPattern(), 10, CollisionMode::kOff);
  const Evaluation before = Evaluate(request);
  // At the build, at a collision of step 3, at the stepping of step 3.
  for (const std::size_t stop_at : {std::size_t{0}, std::size_t{7}, std::size_t{8}}) {
    StopAfter stop(stop_at);
    const Evaluation e = Evaluate(request, &stop);
    EXPECT_EQ(e.status, EvaluationStatus::kAbandoned) << stop_at;
    EXPECT_EQ(e.fitness, 0.0) << stop_at;
    EXPECT_EQ(e.steps_simulated, stop_at == 0 ? 0u : 3u) << stop_at;
    EXPECT_THAT(e.reason, HasSubstr("abandoned after step")) << stop_at;
    // The phase it was stopped at is not entered; done is said all the same.
    ASSERT_EQ(stop.phases.size(), stop_at + 2) << stop_at;
    EXPECT_EQ(stop.phases.back(), SimulationPhase::kDone) << stop_at;
  }
  // Nothing of the stopped runs is left behind: the same robot gives the same result.
  ExpectSameEvaluation(before, Evaluate(request));
}

TEST(Evaluate, GenomeIsDecodedForTheLayout) {
  EvaluationRequest request;
  Genome genome = RibbonSeedGenome(false, 0.0);
  genome.connections[1].weight = 1.0;  // bias -> ud: fold up everywhere allowed.
  request.robot = genome;
  request.layout.segments = 30;
  request.layout.motor_spacing = 10;
  request.physics.steps = 10;
  const Evaluation e = Evaluate(request);
  EXPECT_EQ(FormatFoldPattern(e.pattern), ".UUUUUUUUU.UUUUUUUUU.UUUUUUUUU");
  EXPECT_EQ(e.segments, 30u);
  EXPECT_EQ(e.motors, 2u);
}

TEST(Evaluate, InvalidInputsAreStatusesWithReasons) {
  EvaluationRequest request = PatternRequest(std::string(60, '.'), 30);
  request.physics.time_step_s = 0.0;
  Evaluation e = Evaluate(request);
  EXPECT_EQ(e.status, EvaluationStatus::kInvalidInput);
  EXPECT_THAT(e.reason, HasSubstr("time_step_s"));

  Genome cyclic = RibbonSeedGenome(false, 0.5);
  cyclic.nodes.push_back({7, NodeKind::kHidden, Activation::kSin});
  cyclic.connections.push_back({10, kNodeUpDown, 7, 1.0, true});
  cyclic.connections.push_back({11, 7, kNodeUpDown, 1.0, true});
  request = EvaluationRequest{};
  request.robot = cyclic;
  e = Evaluate(request);
  EXPECT_EQ(e.status, EvaluationStatus::kInvalidInput);
  EXPECT_THAT(e.reason, HasSubstr("closes a cycle"));

  request = PatternRequest(std::string(60, '.'), 30);
  request.layout.segments = 90;
  EXPECT_THAT(Evaluate(request).reason, HasSubstr("60 segments but the ribbon has 90"));
}

}  // namespace
}  // namespace ribo

namespace ribo {
namespace {

// The angle between the first two bodies, from their poses: what the hinge joining them did.
class HingeAngleRecorder : public StepObserver {
 public:
  void Built(const BuiltRobot& /*robot*/) override {}
  void Stepped(std::uint32_t step, const std::vector<BodyPose>& poses) override {
    const Eigen::Quaterniond a(poses[0].quaternion[0], poses[0].quaternion[1],
                               poses[0].quaternion[2], poses[0].quaternion[3]);
    const Eigen::Quaterniond b(poses[1].quaternion[0], poses[1].quaternion[1],
                               poses[1].quaternion[2], poses[1].quaternion[3]);
    angles.resize(step + 1);
    angles[step] = a.angularDistance(b);
  }
  std::vector<double> angles;  // By steps done.
};

TEST(Drive, AVelocitySineMovesTheHingeByItsIntegral) {
  // Two light parts (a hinge at the middle of 20 segments): the motor's torque is ample, so the
  // hinge turns at the commanded A sin(w t) and its angle after n steps is the sum of those
  // velocities times the step, below the 45-degree stops for A = 0.5 rad/s.
  EvaluationRequest request = PatternRequest(std::string(20, '.'), 10);
  request.physics.drive = Drive::kVelocitySine;
  request.physics.amplitude_rad = 0.5;
  request.physics.steps = 160;
  HingeAngleRecorder hinge;
  const Evaluation result = Evaluate(request, nullptr, &hinge);
  ASSERT_EQ(result.status, EvaluationStatus::kOk) << result.reason;
  double integral = 0.0;
  double widest = 0.0;
  for (std::uint32_t n = 1; n <= 160; ++n) {
    integral += 0.5 * std::sin(0.03 * (n - 1)) * 0.01;
    widest = std::max(widest, integral);
    if (n % 20 == 0) {
      EXPECT_NEAR(hinge.angles[n], integral, 0.01) << "after " << n << " steps";
    }
  }
  EXPECT_GT(widest, 0.3);  // It swung well past the tolerance, and back.
  // The angle-target drive of the same robot swings to the stops instead.
  request.physics.drive = Drive::kAngleTarget;
  request.physics.amplitude_rad = 5.0;
  HingeAngleRecorder servo;
  ASSERT_EQ(Evaluate(request, nullptr, &servo).status, EvaluationStatus::kOk);
  EXPECT_GT(servo.angles[52], 0.7);
}

}  // namespace
}  // namespace ribo
