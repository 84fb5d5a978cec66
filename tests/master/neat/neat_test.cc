// Tests of a NEAT run as a state machine: jobs, reports, generations, reproduction, replay.
#include "master/neat/neat.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "common/cppn/network.h"
#include "common/ribbon/seed_genome.h"
#include "master/domains/xor.h"
#include "master/neat/in_process.h"
#include "tests/master/neat/test_genomes.h"

namespace ribo {
namespace {

using testing::MakeGenome;

Neat StartXor(std::uint64_t seed, const NeatConfig& config = {}) {
  Result<Neat> run = Neat::Start(config, XorSeedGenome(), seed);
  EXPECT_TRUE(run.ok()) << run.error();
  return std::move(run).value();
}

Result<double> XorFitness(const Genome& genome) {
  const Result<Score> score = ScoreXor(genome);
  if (!score) return score.failure();
  return score->fitness;
}

// A fitness that depends on the genome only, random-looking, with many ties at 0.
Result<double> HashFitness(const Genome& genome) {
  double sum = 0.0;
  for (const ConnectionGene& gene : genome.connections) sum += gene.weight * (gene.from + 1);
  return std::max(0.0, std::fmod(std::fabs(sum) * 7.3, 3.0) - 1.0);
}

TEST(NeatStart, InitialMutationsSetHowFarTheFirstGenerationStrays) {
  const Genome seed = RibbonSeedGenome(false, 0.0);
  const auto grown = [&](std::uint32_t mutations) {
    NeatConfig config;
    config.initial_mutations = mutations;
    const Result<Neat> run = Neat::Start(config, seed, 1);
    EXPECT_TRUE(run.ok()) << run.error();
    std::size_t genes = 0;
    for (const Individual& individual : run->state().population)
      genes += individual.genome.connections.size() - seed.connections.size();
    return genes;
  };
  EXPECT_EQ(grown(0), 0U);  // Random weights on the seed's links, nothing more.
  const std::size_t once = grown(1);
  EXPECT_GT(once, 0U);
  EXPECT_GT(grown(5), 3 * once);
  NeatConfig absurd;
  absurd.initial_mutations = kMaxInitialMutations + 1;
  EXPECT_FALSE(Neat::Start(absurd, seed, 1).ok());
}

TEST(NeatStart, MutatesTheSeedIntoTheFirstGeneration) {
  const Genome seed = RibbonSeedGenome(false, 0.0);
  const Result<Neat> run = Neat::Start(NeatConfig{}, seed, 1);
  ASSERT_TRUE(run.ok()) << run.error();
  const auto& population = run->state().population;
  ASSERT_EQ(population.size(), 100U);
  std::set<std::uint64_t> ids;
  std::size_t larger = 0;
  for (const Individual& individual : population) {
    const Genome& genome = individual.genome;
    ids.insert(genome.id);
    ASSERT_TRUE(Network::Compile(genome).ok());
    // The seed's genes are all there, with new weights.
    for (std::size_t i = 0; i < seed.connections.size(); ++i) {
      EXPECT_EQ(genome.connections[i].innovation, seed.connections[i].innovation);
      EXPECT_EQ(genome.connections[i].from, seed.connections[i].from);
      EXPECT_EQ(genome.connections[i].to, seed.connections[i].to);
    }
    EXPECT_NE(genome.connections[0].weight, 0.0);
    if (genome.connections.size() > seed.connections.size()) {
      ++larger;
    } else {
      EXPECT_EQ(genome.nodes, seed.nodes);  // Unconnected x, as in the seed.
    }
  }
  EXPECT_EQ(ids.size(), 100U);
  // Add link (0.1) and add node (0.05) reach some members, not most.
  EXPECT_GT(larger, 3U);
  EXPECT_LT(larger, 35U);
  EXPECT_FALSE(run->state().species.empty());
}

TEST(NeatStart, RefusesABadConfigOrSeed) {
  NeatConfig small;
  small.population_size = 1;
  EXPECT_FALSE(Neat::Start(small, XorSeedGenome(), 1).ok());

  const Genome cyclic =
      MakeGenome({4, 5}, {{0, 0, 4}, {1, 4, 5}, {2, 5, 4, 1.0, false}, {3, 5, 3}});
  const Result<Neat> run = Neat::Start(NeatConfig{}, cyclic, 1);
  ASSERT_FALSE(run.ok());
  EXPECT_NE(run.error().find("cycle"), std::string::npos) << run.error();

  const Genome unsorted = MakeGenome({}, {{1, 0, 3}, {0, 1, 3}});
  EXPECT_FALSE(Neat::Start(NeatConfig{}, unsorted, 1).ok());
}

TEST(NeatReport, RecordsOnceAndRefusesWhatDoesNotFit) {
  Neat run = StartXor(1);
  EXPECT_EQ(run.PendingJobs().size(), 100U);
  EXPECT_EQ(run.PendingJobs()[7].key, (JobKey{0, 7}));
  EXPECT_EQ(run.PendingJobs()[7].genome, &run.state().population[7].genome);

  EXPECT_EQ(run.Report({0, 7}, 2.5).value(), ReportOutcome::kRecorded);
  EXPECT_EQ(run.Report({0, 7}, 2.5).value(), ReportOutcome::kAlreadyRecorded);
  EXPECT_FALSE(run.Report({0, 7}, 3.0).ok());
  EXPECT_EQ(*run.state().population[7].fitness, 2.5);
  EXPECT_FALSE(run.Report({0, 100}, 1.0).ok());
  EXPECT_FALSE(run.Report({1, 0}, 1.0).ok());
  EXPECT_FALSE(run.Report({0, 0}, std::nan("")).ok());
  EXPECT_FALSE(run.Report({0, 0}, HUGE_VAL).ok());
  EXPECT_EQ(run.PendingJobs().size(), 99U);
  EXPECT_FALSE(run.Complete());
}

TEST(NeatAdvance, WaitsForEveryResultAndChangesNothingBefore) {
  Neat run = StartXor(2);
  for (std::uint32_t i = 0; i < 99; ++i) ASSERT_TRUE(run.Report({0, i}, 1.0).ok());
  const RunState before = run.state();
  const Result<GenerationStats> early = run.Advance();
  ASSERT_FALSE(early.ok());
  EXPECT_NE(early.error().find("1 of 100"), std::string::npos) << early.error();
  EXPECT_EQ(run.state(), before);

  ASSERT_TRUE(run.Report({0, 99}, 4.0).ok());
  const Result<GenerationStats> stats = run.Advance();
  ASSERT_TRUE(stats.ok()) << stats.error();
  EXPECT_EQ(stats->generation, 0U);
  EXPECT_EQ(stats->best_fitness, 4.0);
  EXPECT_DOUBLE_EQ(stats->mean_fitness, (99.0 + 4.0) / 100.0);
  EXPECT_EQ(stats->champion_id, before.population[99].genome.id);
  EXPECT_EQ(stats->evaluations, 100U);
  EXPECT_EQ(run.generation(), 1U);
  EXPECT_EQ(run.PendingJobs().size(), 100U);
  EXPECT_EQ(run.PendingJobs()[0].key.generation, 1U);
  // A late result of the closed generation is harmless.
  EXPECT_EQ(run.Report({0, 3}, 1.0).value(), ReportOutcome::kStale);
  EXPECT_EQ(run.state().history, std::vector<GenerationStats>{*stats});
}

TEST(NeatAdvance, KeepsThePopulationSizeExactly) {
  for (std::uint32_t size : {2U, 7U, 37U, 100U, 250U}) {
    NeatConfig config;
    config.population_size = size;
    Neat run = StartXor(size, config);
    for (int g = 0; g < 25; ++g) {
      ASSERT_TRUE(EvaluateGeneration(run, HashFitness).ok());
      ASSERT_EQ(run.state().population.size(), size) << "generation " << g;
      std::set<std::uint32_t> species;
      for (const Individual& individual : run.state().population) {
        species.insert(individual.species);
      }
      ASSERT_EQ(species.size(), run.state().species.size());
    }
  }
}

// Checks over `generations` generations that the champion survives unchanged; returns the
// number of elites (members that keep a genome of the previous generation) per generation.
std::vector<std::int64_t> CheckChampionSurvives(Neat& run, int generations) {
  std::vector<std::int64_t> elite_counts;
  for (int g = 0; g < generations; ++g) {
    const std::vector<Individual> before = run.state().population;
    const Result<GenerationStats> stats = EvaluateGeneration(run, HashFitness);
    EXPECT_TRUE(stats.ok());
    if (!stats.ok()) break;
    const auto champion = std::find_if(
        before.begin(), before.end(),
        [&](const Individual& individual) { return individual.genome.id == stats->champion_id; });
    EXPECT_NE(champion, before.end());
    const auto& next = run.state().population;
    EXPECT_TRUE(std::any_of(
        next.begin(), next.end(),
        [&](const Individual& individual) { return individual.genome == champion->genome; }))
        << "generation " << g;
    // Only elites keep an id of the last generation.
    std::set<std::uint64_t> old_ids;
    for (const Individual& individual : before) old_ids.insert(individual.genome.id);
    elite_counts.push_back(std::count_if(next.begin(), next.end(), [&](const Individual& i) {
      return old_ids.count(i.genome.id) > 0;
    }));
  }
  return elite_counts;
}

TEST(NeatAdvance, ElitismKeepsTheChampionUnchanged) {
  Neat run = StartXor(3);
  for (std::int64_t elites : CheckChampionSurvives(run, 30)) {
    EXPECT_GE(elites, 1);
    EXPECT_LE(elites, 20);  // About 10% of 100.
  }
}

TEST(NeatAdvance, TheChampionSurvivesEvenWithoutElitism) {
  NeatConfig config;
  config.elitism = 0.0;
  Neat run = StartXor(3, config);
  for (std::int64_t elites : CheckChampionSurvives(run, 30)) EXPECT_EQ(elites, 1);
}

TEST(NeatAdvance, BestFitnessNeverDropsWithElitism) {
  Neat run = StartXor(4);
  double best = 0.0;
  for (int g = 0; g < 40; ++g) {
    const Result<GenerationStats> stats = EvaluateGeneration(run, XorFitness);
    ASSERT_TRUE(stats.ok());
    EXPECT_GE(stats->best_fitness, best);
    best = stats->best_fitness;
  }
  EXPECT_EQ(run.state().best_fitness, best);
}

TEST(NeatAdvance, SurvivesGenerationsWhereEveryFitnessIsZero) {
  Neat run = StartXor(5);
  const auto zero = [](const Genome&) -> Result<double> { return 0.0; };
  for (int g = 0; g < 40; ++g) {
    const Result<GenerationStats> stats = EvaluateGeneration(run, zero);
    ASSERT_TRUE(stats.ok()) << stats.error();
    EXPECT_EQ(stats->best_fitness, 0.0);
    ASSERT_EQ(run.state().population.size(), 100U);
  }
  // Evolution went on: structure still grows without any fitness signal.
  std::size_t grown = 0;
  for (const Individual& individual : run.state().population) {
    grown += individual.genome.connections.size() > 3;
  }
  EXPECT_GT(grown, 0U);
  // Then fitness appears, and the run uses it.
  for (int g = 0; g < 60; ++g) ASSERT_TRUE(EvaluateGeneration(run, XorFitness).ok());
  EXPECT_GT(run.state().best_fitness, 9.0);
}

TEST(NeatAdvance, WithEveryFitnessTiedParentsComeFromTheWholeSpecies) {
  // No crossover and no mutation: each offspring is a copy of the parent drawn for it.
  NeatConfig config;
  config.elitism = 0.0;
  config.crossover_share = 0.0;
  config.weight_mutation_probability = 0.0;
  config.add_link_probability = 0.0;
  config.add_node_probability = 0.0;
  Neat run = StartXor(6, config);
  ASSERT_EQ(run.state().species.size(), 1U);  // The seed's copies differ only in weights.
  const std::vector<Individual> parents = run.state().population;
  ASSERT_TRUE(EvaluateGeneration(run, [](const Genome&) -> Result<double> { return 0.0; }).ok());
  std::set<std::size_t> drawn;
  for (const Individual& child : run.state().population) {
    for (std::size_t p = 0; p < parents.size(); ++p) {
      if (parents[p].genome.connections == child.genome.connections) drawn.insert(p);
    }
  }
  // 100 uniform draws from 100 hit about 63 different parents; the best 20% would be 20.
  EXPECT_GT(drawn.size(), 45U);
  EXPECT_GT(*drawn.rbegin(), 80U);  // Also from the end of the list.
}

TEST(NeatAdvance, BreedsTheConfiguredShareByCrossover) {
  Neat run = StartXor(8);
  std::uint64_t crossover = 0;
  std::uint64_t mutation = 0;
  for (int g = 0; g < 30; ++g) {
    const Result<GenerationStats> stats = EvaluateGeneration(run, HashFitness);
    ASSERT_TRUE(stats.ok()) << stats.error();
    EXPECT_EQ(stats->elites + stats->crossover_offspring + stats->mutation_offspring, 100U);
    EXPECT_GE(stats->elites, 1U);
    crossover += stats->crossover_offspring;
    mutation += stats->mutation_offspring;
  }
  // Every non-elite offspring draws crossover with chance 0.5, also in species of one member.
  const double n = static_cast<double>(crossover + mutation);
  const double share = static_cast<double>(crossover) / n;
  EXPECT_NEAR(share, 0.5, 4 * std::sqrt(0.25 / n)) << crossover << " of " << n;
}

TEST(NeatAdvance, CrossoverOffspringAreNotMutated) {
  // Every mutation certain, but all offspring from crossover: no new structure appears.
  NeatConfig config;
  config.crossover_share = 1.0;
  config.weight_mutation_probability = 1.0;
  config.add_link_probability = 1.0;
  config.add_node_probability = 1.0;
  Neat run = StartXor(9, config);
  ASSERT_TRUE(EvaluateGeneration(run, HashFitness).ok());
  std::set<double> weights;
  for (const Individual& individual : run.state().population) {
    for (const ConnectionGene& gene : individual.genome.connections) weights.insert(gene.weight);
  }
  const std::uint64_t numbered = run.state().innovations.next_innovation;
  const std::uint32_t nodes = run.state().innovations.next_node_id;
  const Result<GenerationStats> stats = EvaluateGeneration(run, HashFitness);
  ASSERT_TRUE(stats.ok()) << stats.error();
  EXPECT_EQ(stats->mutation_offspring, 0U);
  EXPECT_EQ(run.state().innovations.next_innovation, numbered);
  EXPECT_EQ(run.state().innovations.next_node_id, nodes);
  for (const Individual& individual : run.state().population) {
    for (const ConnectionGene& gene : individual.genome.connections) {
      EXPECT_TRUE(weights.count(gene.weight)) << "a weight no parent had: " << gene.weight;
    }
  }
}

TEST(NeatAdvance, StagnationNeverKillsTheBestSpecies) {
  NeatConfig config;
  config.stagnation_generations = 2;
  Neat run = StartXor(6, config);
  // Constant fitness: no species ever improves after its first generation.
  const auto constant = [](const Genome&) -> Result<double> { return 1.0; };
  for (std::uint32_t g = 0; g < 20; ++g) {
    const Individual champion = run.state().population[0];  // The first of equals.
    ASSERT_TRUE(EvaluateGeneration(run, constant).ok());
    const auto& next = run.state().population;
    ASSERT_EQ(next.size(), 100U);
    EXPECT_TRUE(std::any_of(next.begin(), next.end(), [&](const Individual& individual) {
      return individual.genome.id == champion.genome.id;
    }));
    // Only the champion's species and species younger than the limit had offspring.
    for (const Species& species : run.state().species) {
      const bool founded_now = species.last_improvement_generation == g + 1;
      const bool fresh = g - species.last_improvement_generation < 2;
      EXPECT_TRUE(founded_now || fresh || species.id == champion.species)
          << "generation " << g << ", species " << species.id;
    }
  }
}

TEST(NeatAdvance, NumbersEachStructuralChangeOncePerGeneration) {
  NeatConfig config;
  config.add_link_probability = 0.5;
  config.add_node_probability = 0.3;
  Neat run = StartXor(7, config);
  std::size_t shared = 0;  // New genes that reused a number given earlier in their generation.
  for (int g = 0; g < 10; ++g) {
    const std::uint64_t first_new = run.state().innovations.next_innovation;
    ASSERT_TRUE(EvaluateGeneration(run, HashFitness).ok());
    // New genes of this generation: one number per (from, to), and only numbers just given.
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint64_t> seen;
    std::size_t new_genes = 0;
    for (const Individual& individual : run.state().population) {
      for (const ConnectionGene& gene : individual.genome.connections) {
        if (gene.innovation < first_new) continue;
        ++new_genes;
        const auto [it, added] = seen.try_emplace({gene.from, gene.to}, gene.innovation);
        EXPECT_EQ(it->second, gene.innovation) << gene.from << " -> " << gene.to;
      }
    }
    shared += new_genes - seen.size();
    EXPECT_EQ(run.state().innovations.links, seen);
  }
  EXPECT_GT(shared, 0U);  // Some changes were made twice in a generation and share numbers.
}

TEST(NeatReplay, TheSameSeedGivesTheSameRun) {
  Neat a = StartXor(11);
  Neat b = StartXor(11);
  Neat c = StartXor(12);
  for (int g = 0; g < 20; ++g) {
    ASSERT_TRUE(EvaluateGeneration(a, XorFitness).ok());
    ASSERT_TRUE(EvaluateGeneration(b, XorFitness).ok());
    ASSERT_TRUE(EvaluateGeneration(c, XorFitness).ok());
  }
  EXPECT_EQ(a.state(), b.state());
  EXPECT_NE(a.state(), c.state());
}

TEST(NeatReplay, ResultsMayArriveInAnyOrder) {
  Neat in_order = StartXor(13);
  Neat shuffled = StartXor(13);
  Rng order_rng(99);
  for (int g = 0; g < 15; ++g) {
    ASSERT_TRUE(EvaluateGeneration(in_order, XorFitness).ok());
    std::vector<Job> jobs = shuffled.PendingJobs();
    for (std::size_t i = jobs.size(); i > 1; --i) std::swap(jobs[i - 1], jobs[order_rng.Below(i)]);
    for (const Job& job : jobs) {
      ASSERT_TRUE(shuffled.Report(job.key, XorFitness(*job.genome).value()).ok());
      ASSERT_TRUE(shuffled.Report(job.key, XorFitness(*job.genome).value()).ok());  // Repeats.
    }
    ASSERT_TRUE(shuffled.Advance().ok());
  }
  EXPECT_EQ(in_order.state(), shuffled.state());
}

TEST(NeatXor, SolvesXor) {
  int solved = 0;
  for (std::uint64_t seed = 0; seed < 10; ++seed) {
    Neat run = StartXor(100 + seed);
    bool done = false;
    for (int g = 0; g < 200 && !done; ++g) {
      ASSERT_TRUE(EvaluateGeneration(run, XorFitness).ok());
      done = ScoreXor(*run.state().best_genome).value().solved;
    }
    solved += done;
  }
  EXPECT_GE(solved, 9);
}

}  // namespace
}  // namespace ribo
