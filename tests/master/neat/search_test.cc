// Tests of the search modes beyond the paper: novelty's arithmetic, the MAP-Elites grid, and
// NEAT runs that select by them.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "master/domains/xor.h"
#include "master/neat/in_process.h"
#include "master/neat/map_elites.h"
#include "master/neat/neat.h"
#include "master/neat/novelty.h"

namespace ribo {
namespace {

TEST(Novelty, IsTheMeanDistanceToTheNearestOthers) {
  const std::vector<Behaviour> population = {{0.0}, {1.0}, {3.0}};
  const std::vector<Behaviour> archive = {{10.0}};
  const std::vector<double> novelty = Novelty(population, archive, 2);
  EXPECT_DOUBLE_EQ(novelty[0], (1.0 + 3.0) / 2);
  EXPECT_DOUBLE_EQ(novelty[1], (1.0 + 2.0) / 2);
  EXPECT_DOUBLE_EQ(novelty[2], (2.0 + 3.0) / 2);
  // More neighbours than there are others: all of them.
  EXPECT_DOUBLE_EQ(Novelty(population, archive, 15)[0], (1.0 + 3.0 + 10.0) / 3);
  EXPECT_EQ(Novelty({{4.0, 2.0}}, {}, 15), std::vector<double>{0.0});
  // Euclidean in every dimension.
  EXPECT_DOUBLE_EQ(Novelty({{0.0, 0.0}, {3.0, 4.0}}, {}, 1)[0], 5.0);
}

TEST(Novelty, TheArchiveThresholdFollowsTheRateOfAdditions) {
  NoveltyConfig config;
  config.max_additions = 2;
  std::vector<Behaviour> archive;
  std::uint32_t added = 0;
  const std::vector<Behaviour> population = {{0.0}, {1.0}, {2.0}, {3.0}};
  // Three above the threshold: more than two joined, so it rises.
  double threshold = GrowArchive(population, {0.5, 2.0, 3.0, 4.0}, 1.0, config, archive, added);
  EXPECT_EQ(added, 3U);
  EXPECT_EQ(archive, (std::vector<Behaviour>{{1.0}, {2.0}, {3.0}}));
  EXPECT_DOUBLE_EQ(threshold, 1.0 * config.threshold_raise);
  // None above: it falls.
  threshold = GrowArchive(population, {0.1, 0.1, 0.1, 0.1}, threshold, config, archive, added);
  EXPECT_EQ(added, 0U);
  EXPECT_DOUBLE_EQ(threshold, 1.2 * 0.95);
  // Some, not too many: it stays. Equal to the threshold is not above it.
  threshold =
      GrowArchive(population, {threshold, 5.0, 0.0, 0.0}, threshold, config, archive, added);
  EXPECT_EQ(added, 1U);
  EXPECT_DOUBLE_EQ(threshold, 1.2 * 0.95);
  EXPECT_EQ(archive.size(), 4U);
}

TEST(Novelty, RanksShareTiesAndBlendWithTheObjective) {
  const std::vector<double> ranks = ScaledRanks({5.0, 1.0, 5.0, 3.0});
  EXPECT_DOUBLE_EQ(ranks[0], 2.5 / 3);
  EXPECT_DOUBLE_EQ(ranks[1], 0.0);
  EXPECT_DOUBLE_EQ(ranks[2], 2.5 / 3);
  EXPECT_DOUBLE_EQ(ranks[3], 1.0 / 3);
  EXPECT_EQ(ScaledRanks({7.0}), std::vector<double>{0.5});

  const std::vector<double> novelty = {4.0, 1.0, 2.0};
  const std::vector<double> objective = {0.0, 9.0, 1.0};
  EXPECT_EQ(NoveltyScores(novelty, objective, 0.0), novelty);  // Raw novelty.
  const std::vector<double> half = NoveltyScores(novelty, objective, 0.5);
  EXPECT_DOUBLE_EQ(half[0], 0.5 * 1.0 + 0.5 * 0.0);
  EXPECT_DOUBLE_EQ(half[1], 0.5 * 0.0 + 0.5 * 1.0);
  EXPECT_DOUBLE_EQ(half[2], 0.5 * 0.5 + 0.5 * 0.5);
  EXPECT_EQ(NoveltyScores(novelty, objective, 1.0), ScaledRanks(objective));
}

TEST(MapElites, CellsSplitEachDescriptorEvenly) {
  MapElitesConfig config;  // 10 x 10; heights up to 1, fold shares up to 1.
  EXPECT_EQ(CellOf({0.0, 0.0}, config), 0U);
  EXPECT_EQ(CellOf({0.05, 0.95}, config), 9U);
  EXPECT_EQ(CellOf({0.15, 0.0}, config), 10U);
  EXPECT_EQ(CellOf({0.999, 0.999}, config), 99U);
  EXPECT_EQ(CellOf({7.0, 1.0}, config), 99U);  // Beyond the top: the last bin.
  EXPECT_EQ(CellOf({-1.0, std::numeric_limits<double>::quiet_NaN()}, config), 0U);
  config.max_height_ratio = 2.0;
  config.height_bins = 4;
  config.fold_bins = 3;
  EXPECT_EQ(config.cells(), 12U);
  EXPECT_EQ(CellOf({1.0, 0.5}, config), 2U * 3 + 1);
}

TEST(MapElites, ACellKeepsItsBestAndTheGridStaysInOrder) {
  std::vector<Elite> grid;
  EXPECT_TRUE(PlaceElite(grid, {.cell = 7, .fitness = 1.0, .objective = 1.0}));
  EXPECT_TRUE(PlaceElite(grid, {.cell = 2, .fitness = 3.0, .objective = 3.0}));
  EXPECT_FALSE(PlaceElite(grid, {.cell = 7, .fitness = 1.0, .objective = 1.0}));  // A tie.
  EXPECT_FALSE(PlaceElite(grid, {.cell = 2, .fitness = 2.0, .objective = 2.0}));
  EXPECT_TRUE(PlaceElite(grid, {.cell = 7, .fitness = 0.0, .objective = 1.5}));  // By objective.
  ASSERT_EQ(grid.size(), 2U);
  EXPECT_EQ(grid[0].cell, 2U);
  EXPECT_EQ(grid[1].cell, 7U);
  EXPECT_EQ(grid[1].objective, 1.5);
  EXPECT_DOUBLE_EQ(QdScore(grid), 3.0);
  EXPECT_DOUBLE_EQ(Coverage(grid, MapElitesConfig{}), 0.02);
}

// An assessment that depends on the genome alone: XOR's fitness, the network's four answers as
// behaviour, and a niche from its size and weights.
Result<Assessment> XorAssessment(const Genome& genome) {
  const Result<Score> score = ScoreXor(genome);
  if (!score) return score.failure();
  Assessment assessment{score->fitness, score->fitness, {}, {}};
  double weights = 0.0;
  for (const ConnectionGene& gene : genome.connections) weights += std::fabs(gene.weight);
  assessment.behaviour = {weights, static_cast<double>(genome.connections.size()),
                          static_cast<double>(genome.nodes.size()), score->fitness};
  assessment.niche = {std::fmod(weights, 1.0), static_cast<double>(genome.nodes.size()) / 20.0};
  return assessment;
}

Neat StartXor(const NeatConfig& config, std::uint64_t seed) {
  Result<Neat> run = Neat::Start(config, XorSeedGenome(), seed);
  EXPECT_TRUE(run.ok()) << run.error();
  return std::move(run).value();
}

TEST(NoveltySearch, GrowsAnArchiveAndReportsTheFitnessUnchanged) {
  NeatConfig config;
  config.population_size = 40;
  config.search = SearchMode::kNovelty;
  config.novelty.initial_threshold_m = 0.5;
  Neat run = StartXor(config, 5);
  std::uint32_t archive = 0;
  for (int g = 0; g < 8; ++g) {
    const Result<GenerationStats> stats = AssessGeneration(run, XorAssessment);
    ASSERT_TRUE(stats.ok()) << stats.error();
    EXPECT_GE(stats->archive_size, archive);
    archive = stats->archive_size;
    EXPECT_GT(stats->novelty_threshold, 0.0);
    EXPECT_LE(stats->best_fitness, 16.0);  // XOR's scale: the fitness, not the novelty.
  }
  EXPECT_GT(archive, 0U);
  EXPECT_EQ(run.state().novelty_archive.size(), archive);
  // The same seed, the same run.
  Neat again = StartXor(config, 5);
  for (int g = 0; g < 8; ++g) ASSERT_TRUE(AssessGeneration(again, XorAssessment).ok());
  EXPECT_EQ(again.state(), run.state());
}

TEST(NoveltySearch, RefusesAMissingOrMisshapenBehaviour) {
  NeatConfig config;
  config.population_size = 10;
  config.search = SearchMode::kNovelty;
  Neat run = StartXor(config, 6);
  const std::vector<Job> jobs = run.PendingJobs();
  EXPECT_FALSE(run.Report(jobs[0].key, 1.0).ok());  // No behaviour.
  ASSERT_TRUE(run.Report(jobs[0].key, Assessment{1.0, 1.0, {1.0, 2.0}, {}}).ok());
  const Result<ReportOutcome> longer = run.Report(jobs[1].key, Assessment{1.0, 1.0, {1, 2, 3}, {}});
  ASSERT_FALSE(longer.ok());
  EXPECT_NE(longer.error().find("3 values"), std::string::npos) << longer.error();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(run.Report(jobs[1].key, Assessment{1.0, 1.0, {nan, 2.0}, {}}).ok());
  EXPECT_FALSE(run.Report(jobs[1].key, Assessment{1.0, nan, {1.0, 2.0}, {}}).ok());
}

TEST(MapElitesSearch, BreedsEveryChildFromTheGrid) {
  NeatConfig config;
  config.population_size = 30;
  config.search = SearchMode::kMapElites;
  Neat run = StartXor(config, 7);
  double qd = 0.0;
  for (int g = 0; g < 6; ++g) {
    const Result<GenerationStats> stats = AssessGeneration(run, XorAssessment);
    ASSERT_TRUE(stats.ok()) << stats.error();
    EXPECT_EQ(stats->mutation_offspring, 30U);
    EXPECT_EQ(stats->elites + stats->crossover_offspring, 0U);
    EXPECT_GE(stats->qd_score, qd);  // An elite is only ever replaced by a better one.
    qd = stats->qd_score;
    EXPECT_EQ(stats->archive_size, run.state().elites.size());
    EXPECT_DOUBLE_EQ(stats->coverage, stats->archive_size / 100.0);
  }
  std::set<std::uint32_t> cells;
  for (const Elite& elite : run.state().elites) {
    EXPECT_EQ(elite.cell, CellOf(elite.niche, config.map_elites));
    cells.insert(elite.cell);
  }
  EXPECT_EQ(cells.size(), run.state().elites.size());
  EXPECT_GT(cells.size(), 1U);
}

TEST(MapElitesSearch, AGridOfWalkersOnlyBreedsFromTheGenerationUntilOneWalks) {
  NeatConfig config;
  config.population_size = 30;
  config.search = SearchMode::kMapElites;
  config.map_elites.admit_rejected = false;
  // Two generations in which nothing walks, as on the plateau: the grid stays empty, and the
  // children are still bred, from the members just evaluated.
  const auto rejected = [](const Genome& genome) -> Result<Assessment> {
    Assessment a = XorAssessment(genome).value();
    a.fitness = a.objective = 0.0;
    a.barred_from_grid = true;
    return a;
  };
  Neat run = StartXor(config, 11);
  for (int g = 0; g < 2; ++g) {
    const Result<GenerationStats> stats = AssessGeneration(run, rejected);
    ASSERT_TRUE(stats.ok()) << stats.error();
    EXPECT_EQ(stats->archive_size, 0U);
    EXPECT_EQ(stats->mutation_offspring, 30U);
    EXPECT_EQ(run.state().population.size(), 30U);
  }
  // Then every other member walks: only those hold cells.
  std::set<std::uint64_t> walkers;
  for (const Job& job : run.PendingJobs()) {
    Assessment a = XorAssessment(*job.genome).value();
    if (job.key.individual % 2 == 1) {
      a = rejected(*job.genome).value();
    } else {
      walkers.insert(job.genome->id);
    }
    ASSERT_TRUE(run.Report(job.key, a).ok());
  }
  ASSERT_TRUE(run.Advance().ok());
  ASSERT_FALSE(run.state().elites.empty());
  for (const Elite& elite : run.state().elites) EXPECT_TRUE(walkers.contains(elite.genome.id));
}

TEST(ObjectiveSearch, SelectsByTheObjectiveAndReportsTheFitness) {
  // Every fitness 0, as on the plateau; the objective alone tells the members apart.
  const auto graded = [](const Genome& genome) -> Result<Assessment> {
    double weights = 0.0;
    for (const ConnectionGene& gene : genome.connections) weights += gene.weight;
    return Assessment{0.0, -std::fabs(weights), {}, {}};
  };
  const auto flat = [](const Genome&) -> Result<Assessment> {
    return Assessment{0.0, 0.0, {}, {}};
  };
  NeatConfig config;
  config.population_size = 30;
  Neat sloped = StartXor(config, 8);
  Neat plateau = StartXor(config, 8);
  for (int g = 0; g < 4; ++g) {
    const Result<GenerationStats> a = AssessGeneration(sloped, graded);
    const Result<GenerationStats> b = AssessGeneration(plateau, flat);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_EQ(a->best_fitness, 0.0);
    EXPECT_EQ(a->mean_fitness, 0.0);
  }
  EXPECT_NE(sloped.state().population, plateau.state().population);
  // The elite of the champion's species is the member of highest objective, unchanged.
  Neat once = StartXor(config, 9);
  const std::vector<Job> jobs = once.PendingJobs();
  std::size_t best = 0;
  double best_objective = -1e300;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const Assessment a = graded(*jobs[i].genome).value();
    if (a.objective > best_objective) {
      best_objective = a.objective;
      best = i;
    }
    ASSERT_TRUE(once.Report(jobs[i].key, a).ok());
  }
  const std::vector<ConnectionGene> champion = jobs[best].genome->connections;
  ASSERT_TRUE(once.Advance().ok());
  bool kept = false;
  for (const Individual& individual : once.state().population)
    kept = kept || individual.genome.connections == champion;
  EXPECT_TRUE(kept);
}

}  // namespace
}  // namespace ribo
