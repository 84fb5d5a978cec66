// Tests of the problems with known solutions and of the trial statistics.
#include <gtest/gtest.h>

#include "common/ribbon/seed_genome.h"
#include "master/domains/fold_target.h"
#include "master/domains/trials.h"
#include "master/domains/xor.h"
#include "master/neat/in_process.h"
#include "master/neat/neat.h"
#include "tests/master/neat/test_genomes.h"

namespace ribo {
namespace {

using testing::MakeGenome;

TEST(Xor, ScoresAHandMadeSolution) {
  // Hidden 4 = sigmoid(in0 + in1 - 0.5) (or), hidden 5 = sigmoid(in0 + in1 - 1.5) (and);
  // out = sigmoid(4 * (h4 - h5) - 1)... with weights large enough to saturate.
  const Genome solution = MakeGenome({4, 5}, {{0, 0, 4, 5.0},
                                              {1, 1, 4, 5.0},
                                              {2, 2, 4, -2.5},
                                              {3, 0, 5, 5.0},
                                              {4, 1, 5, 5.0},
                                              {5, 2, 5, -7.5},
                                              {6, 4, 3, 5.0},
                                              {7, 5, 3, -10.0},
                                              {8, 2, 3, -2.5}});
  const Score score = ScoreXor(solution).value();
  EXPECT_TRUE(score.solved);
  EXPECT_GT(score.fitness, 15.9);
}

TEST(Xor, TheSeedIsNoSolution) {
  // All weights 0: every output is 0.5, an error of 0.5 in each case.
  const Score score = ScoreXor(XorSeedGenome()).value();
  EXPECT_FALSE(score.solved);
  EXPECT_DOUBLE_EQ(score.fitness, 4.0);
  EXPECT_FALSE(ScoreXor(RibbonSeedGenome(false, 1.0)).ok());  // Two outputs.
}

TEST(FoldTarget, TheReferenceGenomeIsTheOptimum) {
  const FoldTarget target = DefaultFoldTarget();
  EXPECT_EQ(target.pattern.size(), 60U);
  const Score best = ScoreFoldTarget(FoldTargetReferenceGenome(), target).value();
  EXPECT_TRUE(best.solved);
  EXPECT_EQ(best.fitness, 1.0);
  const Score seed = ScoreFoldTarget(RibbonSeedGenome(false, 0.0), target).value();
  EXPECT_FALSE(seed.solved);
  EXPECT_LT(seed.fitness, 0.5);
  EXPECT_FALSE(ScoreFoldTarget(XorSeedGenome(), target).ok());
}

TEST(FoldTarget, EvolutionClimbsTowardsTheTarget) {
  const Problem problem = FoldTargetProblem(DefaultFoldTarget());
  Neat run = Neat::Start(NeatConfig{}, problem.seed, 3).value();
  for (int g = 0; g < 40; ++g) {
    ASSERT_TRUE(EvaluateGeneration(run, [&](const Genome& genome) -> Result<double> {
                  return problem.score(genome).value().fitness;
                }).ok());
  }
  // Better than the first generation's best by several positions of the 58.
  EXPECT_GT(run.state().best_fitness, run.state().history.front().best_fitness + 3.0 / 58);
}

TEST(FoldTarget, TheThresholdKeepsTheSpeciesCountNearItsTargetAsGenomesGrow) {
  // Genomes grow past 20 genes in this run; the species must not merge into one.
  const Problem problem = FoldTargetProblem(DefaultFoldTarget());
  const NeatConfig config;
  Neat run = Neat::Start(config, problem.seed, 1).value();
  for (int g = 0; g < 250; ++g) {
    ASSERT_TRUE(EvaluateGeneration(run, [&](const Genome& genome) -> Result<double> {
                  return problem.score(genome).value().fitness;
                }).ok());
  }
  std::size_t genes = 0;
  for (const Individual& individual : run.state().population) {
    genes += individual.genome.connections.size();
  }
  EXPECT_GT(genes, 20U * run.state().population.size());
  double late = 0;
  std::uint32_t fewest = config.population_size;
  for (std::size_t g = 150; g < 250; ++g) {
    late += run.state().history[g].species;
    fewest = std::min(fewest, run.state().history[g].species);
  }
  late /= 100;
  EXPECT_GT(late, 0.5 * config.target_species);
  EXPECT_LT(late, 2.0 * config.target_species);
  EXPECT_GE(fewest, 2U);
}

TEST(Trials, SummarizesSolvedRunsOnly) {
  const std::vector<TrialOutcome> outcomes = {
      {true, 10, 1000, 1}, {false, 500, 50000, 0}, {true, 30, 3000, 2}, {true, 20, 2000, 4}};
  const TrialSummary summary = Summarize(outcomes);
  EXPECT_EQ(summary.runs, 4U);
  EXPECT_EQ(summary.solved, 3U);
  EXPECT_DOUBLE_EQ(summary.mean_evaluations, 2000.0);
  EXPECT_DOUBLE_EQ(summary.median_evaluations, 2000.0);
  EXPECT_DOUBLE_EQ(summary.mean_generations, 20.0);
  EXPECT_DOUBLE_EQ(summary.median_generations, 20.0);
  EXPECT_DOUBLE_EQ(summary.mean_hidden_nodes, 7.0 / 3.0);
  EXPECT_EQ(Summarize({}), TrialSummary{});
}

TEST(Trials, RunsStopAtTheFirstSolvingGeneration) {
  const Result<std::vector<TrialOutcome>> outcomes =
      RunTrials(XorProblem(), NeatConfig{}, 3, 5, 300);
  ASSERT_TRUE(outcomes.ok()) << outcomes.error();
  for (const TrialOutcome& outcome : *outcomes) {
    ASSERT_TRUE(outcome.solved);
    EXPECT_EQ(outcome.evaluations, 100U * outcome.generations);
    EXPECT_GE(outcome.hidden_nodes, 1U);  // XOR is not linearly separable.
  }
  EXPECT_EQ(RunTrials(XorProblem(), NeatConfig{}, 3, 5, 300).value(), *outcomes);
}

}  // namespace
}  // namespace ribo
