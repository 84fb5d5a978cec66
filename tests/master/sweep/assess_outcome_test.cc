// What selection sees of a robot's outcome under each search mode.
#include "master/sweep/assess_outcome.h"

#include <gtest/gtest.h>

#include "tests/common/test_patterns.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;

RibbonLayout Layout() {
  RibbonLayout layout;
  layout.segments = 60;
  layout.motor_spacing = 10;
  return layout;
}

NeatConfig Search(SearchMode mode, bool graded = false) {
  NeatConfig config;
  config.search = mode;
  config.graded_rejection = graded;
  return config;
}

JobOutcome Walked(const std::string& pattern) {
  JobOutcome outcome{pb::OK, 2.5, 60, 5, pattern};
  outcome.displacement = {2.0, -1.5};
  return outcome;
}

TEST(AssessOutcome, ThePapersSearchSeesTheFitnessAlone) {
  const Assessment a = AssessOutcome(Walked(std::string(60, '.')), Layout(), FoldingConfig{},
                                     Search(SearchMode::kObjective));
  EXPECT_EQ(a, (Assessment{2.5, 2.5, {}, {}}));
}

TEST(AssessOutcome, AGradedRejectionScoresBelowEveryValidDesign) {
  const JobOutcome rejected{pb::FOLD_COLLISION, 0.0, 60, 5, testing::CrossingPattern()};
  const Assessment graded =
      AssessOutcome(rejected, Layout(), FoldingConfig{}, Search(SearchMode::kObjective, true));
  EXPECT_EQ(graded.fitness, 0.0);
  EXPECT_LT(graded.objective, 0.0);
  EXPECT_GE(graded.objective, -1.0);
  // Without grading, or for a design that walked, the objective is the fitness.
  EXPECT_EQ(
      AssessOutcome(rejected, Layout(), FoldingConfig{}, Search(SearchMode::kObjective)).objective,
      0.0);
  EXPECT_EQ(AssessOutcome(Walked(std::string(60, '.')), Layout(), FoldingConfig{},
                          Search(SearchMode::kObjective, true))
                .objective,
            2.5);
}

TEST(AssessOutcome, NoveltySeesTheShapeAndTheWalk) {
  const Assessment a = AssessOutcome(Walked(std::string(60, '.')), Layout(), FoldingConfig{},
                                     Search(SearchMode::kNovelty));
  ASSERT_EQ(a.behaviour.size(), kBehaviourSize);
  EXPECT_NEAR(a.behaviour[0], 30.0, 1e-12);  // The far end, 60 segments of 0.5 m on.
  EXPECT_NEAR(a.behaviour[3], 30.0, 1e-12);  // The box's length.
  EXPECT_NEAR(a.behaviour[4], 0.4, 1e-12);
  EXPECT_NEAR(a.behaviour[5], 0.1, 1e-12);
  EXPECT_EQ(a.behaviour[6], 2.0);
  EXPECT_EQ(a.behaviour[7], -1.5);
  // Designs the fold check rejects stay apart by their shapes.
  const JobOutcome rejected{pb::FOLD_COLLISION, 0.0, 60, 5, testing::CrossingPattern()};
  const Assessment other =
      AssessOutcome(rejected, Layout(), FoldingConfig{}, Search(SearchMode::kNovelty));
  EXPECT_NE(other.behaviour, a.behaviour);
  // An outcome without a pattern (an invalid job) has a behaviour of zeros.
  const JobOutcome invalid{pb::INVALID_INPUT, 0.0, 0, 0, ""};
  EXPECT_EQ(
      AssessOutcome(invalid, Layout(), FoldingConfig{}, Search(SearchMode::kNovelty)).behaviour,
      std::vector<double>(kBehaviourSize, 0.0));
}

TEST(AssessOutcome, MapElitesSeesHeightAndFolding) {
  const Assessment a =
      AssessOutcome(Walked(testing::PatternWith(60, {{5, 'U'}, {6, 'U'}, {7, 'D'}})), Layout(),
                    FoldingConfig{}, Search(SearchMode::kMapElites));
  EXPECT_GT(a.niche[0], 0.5);
  EXPECT_DOUBLE_EQ(a.niche[1], 3.0 / 60.0);
  EXPECT_TRUE(a.behaviour.empty());
  EXPECT_FALSE(a.barred_from_grid);
}

TEST(AssessOutcome, AGridOfWalkersBarsEveryOutcomeButOk) {
  NeatConfig walkers = Search(SearchMode::kMapElites);
  walkers.map_elites.admit_rejected = false;
  const JobOutcome rejected{pb::FOLD_COLLISION, 0.0, 60, 5, testing::CrossingPattern()};
  const JobOutcome unstable{pb::UNSTABLE, 0.0, 60, 5, std::string(60, '.')};
  EXPECT_TRUE(AssessOutcome(rejected, Layout(), FoldingConfig{}, walkers).barred_from_grid);
  EXPECT_TRUE(AssessOutcome(unstable, Layout(), FoldingConfig{}, walkers).barred_from_grid);
  EXPECT_FALSE(AssessOutcome(Walked(std::string(60, '.')), Layout(), FoldingConfig{}, walkers)
                   .barred_from_grid);
  // The grid that admits every design (the default), and the other searches, bar nothing.
  EXPECT_FALSE(AssessOutcome(rejected, Layout(), FoldingConfig{}, Search(SearchMode::kMapElites))
                   .barred_from_grid);
  NeatConfig novelty = Search(SearchMode::kNovelty);
  novelty.map_elites.admit_rejected = false;
  EXPECT_FALSE(AssessOutcome(rejected, Layout(), FoldingConfig{}, novelty).barred_from_grid);
}

}  // namespace
}  // namespace ribo
