// The co-evolved controller (docs/model.md "Actuation"): the CPPN's drives reach the hinges, the
// paper's gait is the special case it can express exactly, and a job that cannot say the drives
// is invalid input.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/ribbon/seed_genome.h"
#include "worker/sim/evaluate.h"

namespace ribo {
namespace {

using ::testing::HasSubstr;

// Node ids of the fixed-length co-evolved seed: ud 3, lr 4, phase 5, amplitude 6.
constexpr std::uint32_t kPhase = 5;
constexpr std::uint32_t kAmplitude = 6;

// A seed whose bias drives ud (0.3: fold up wherever allowed; 0: straight), phase and amplitude
// with these weights.
Genome DrivenGenome(double phase_bias, double amplitude_bias, double fold_bias = 0.3) {
  Genome genome = RibbonSeedGenome(false, 0.0, Controller::kCppnPhase);
  for (ConnectionGene& c : genome.connections) {
    if (c.from != kNodeBias) continue;
    if (c.to == kNodeUpDown) c.weight = fold_bias;
    if (c.to == kPhase) c.weight = phase_bias;
    if (c.to == kAmplitude) c.weight = amplitude_bias;
  }
  return genome;
}

EvaluationRequest Request(const Genome& genome, Controller controller, std::uint32_t spacing) {
  EvaluationRequest request;
  request.robot = genome;
  request.layout.segments = 60;
  request.layout.motor_spacing = spacing;
  request.physics.controller = controller;
  request.physics.steps = 400;
  return request;
}

TEST(Controller, OneMotorAtPhaseZeroAndFullLimitIsThePapersGaitBitForBit) {
  // Bias weights of +-100 saturate the outputs to exactly -1 (phase 0) and 1 (scale 1): the
  // paper's drive of motor 0. Dropping the two outputs gives the paper's genome. The ribbon is
  // straight: no part starts inside another, so the motor alone moves it.
  const Genome driven = DrivenGenome(-100.0, 100.0, 0.0);
  Genome paper = driven;
  std::erase_if(paper.nodes,
                [](const NodeGene& n) { return n.id == kPhase || n.id == kAmplitude; });
  std::erase_if(paper.connections,
                [](const ConnectionGene& c) { return c.to == kPhase || c.to == kAmplitude; });
  const Evaluation ours = Evaluate(Request(driven, Controller::kCppnPhase, 30));
  const Evaluation theirs = Evaluate(Request(paper, Controller::kAntiphase, 30));
  ASSERT_EQ(ours.status, EvaluationStatus::kOk) << ours.reason;
  EXPECT_EQ(ours.motors, 1u);
  EXPECT_EQ(ours.pattern, theirs.pattern);
  EXPECT_EQ(ours.fitness, theirs.fitness);
  EXPECT_EQ(ours.end_com, theirs.end_com);
  // It moves: the comparison is not between two still robots.
  EXPECT_GT((ours.end_com - ours.start_com).norm(), 0.1);
}

TEST(Controller, DrivesReachTheHinges) {
  // Scale 0 holds the hinge straight, and the straight ribbon only settles the 1 cm it was
  // dropped; at full scale it moves.
  const Evaluation still =
      Evaluate(Request(DrivenGenome(0.0, -100.0, 0.0), Controller::kCppnPhase, 30));
  const Evaluation moving =
      Evaluate(Request(DrivenGenome(0.0, 100.0, 0.0), Controller::kCppnPhase, 30));
  ASSERT_EQ(still.status, EvaluationStatus::kOk) << still.reason;
  ASSERT_EQ(moving.status, EvaluationStatus::kOk) << moving.reason;
  EXPECT_EQ(still.pattern, moving.pattern);
  EXPECT_LT((still.end_com - still.start_com).norm(), 0.02);
  EXPECT_GT((moving.end_com - moving.start_com).norm(), 0.2);
  // Another phase, the same folds and scale: another gait.
  const Evaluation shifted =
      Evaluate(Request(DrivenGenome(0.5, 100.0, 0.0), Controller::kCppnPhase, 30));
  EXPECT_EQ(shifted.pattern, moving.pattern);
  EXPECT_NE(shifted.end_com, moving.end_com);
}

TEST(Controller, AJobThatCannotSayTheDrivesIsInvalidInput) {
  EvaluationRequest pattern_job;
  pattern_job.robot = FoldPattern(60, Fold::kNone);
  pattern_job.physics.controller = Controller::kCppnPhase;
  Evaluation e = Evaluate(pattern_job);
  EXPECT_EQ(e.status, EvaluationStatus::kInvalidInput);
  EXPECT_THAT(e.reason, HasSubstr("give a genome, not a fold pattern"));

  // The paper's genome has two outputs too few for the co-evolved controller, and the other
  // way round two too many.
  e = Evaluate(Request(RibbonSeedGenome(false, 0.0), Controller::kCppnPhase, 30));
  EXPECT_EQ(e.status, EvaluationStatus::kInvalidInput);
  EXPECT_THAT(e.reason,
              HasSubstr("needs 2 inputs (x, d) and 4 outputs (ud, lr, phase, amplitude)"));
  e = Evaluate(Request(DrivenGenome(0, 0), Controller::kAntiphase, 30));
  EXPECT_EQ(e.status, EvaluationStatus::kInvalidInput);
  EXPECT_THAT(e.reason, HasSubstr("the genome has 2 inputs and 4 outputs"));
}

}  // namespace
}  // namespace ribo
