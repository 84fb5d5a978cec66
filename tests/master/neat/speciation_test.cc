// Tests of compatibility distance, species assignment, the threshold and offspring allotment.
#include "master/neat/speciation.h"

#include <gtest/gtest.h>

#include <numeric>

#include "tests/master/neat/test_genomes.h"

namespace ribo {
namespace {

using testing::MakeGenome;

// a: innovations 0 1 2 4 6 (weights 1); b: 0 1 3 5 7 8 (weights 0.5, 3, ...).
Genome A() {
  return MakeGenome(
      {4, 5}, {{0, 0, 3, 1.0}, {1, 1, 3, 1.0}, {2, 2, 3, 1.0}, {4, 0, 4, 1.0}, {6, 4, 3, 1.0}});
}
Genome B() {
  return MakeGenome({6}, {{0, 0, 3, 0.5},
                          {1, 1, 3, 3.0},
                          {3, 1, 6, 1.0},
                          {5, 6, 3, 1.0},
                          {7, 2, 6, 1.0},
                          {8, 0, 6, 1.0}});
}

TEST(AlignGenes, CountsMatchingDisjointAndExcessGenes) {
  // Matching 0 1; disjoint 2 4 6 (a) and 3 5 (b); excess 7 8 (b, beyond a's largest, 6).
  const Alignment expected{2, 5, 2, 0.5 + 2.0};
  EXPECT_EQ(AlignGenes(A(), B()), expected);
  EXPECT_EQ(AlignGenes(B(), A()), expected);
  EXPECT_EQ(AlignGenes(A(), A()), (Alignment{5, 0, 0, 0.0}));
}

TEST(AlignGenes, GenesBeyondAnEmptyGenomeAreExcess) {
  const Genome empty = MakeGenome({}, {});
  EXPECT_EQ(AlignGenes(A(), empty), (Alignment{0, 0, 5, 0.0}));
}

TEST(CompatibilityDistance, UsesTheSpecCoefficients) {
  // 1.0 * 2 excess + 1.0 * 5 disjoint + 0.1 * mean weight difference 1.25 (small genomes: n = 1).
  EXPECT_DOUBLE_EQ(CompatibilityDistance(A(), B(), NeatConfig{}), 2.0 + 5.0 + 0.125);
  EXPECT_DOUBLE_EQ(CompatibilityDistance(A(), A(), NeatConfig{}), 0.0);
}

TEST(CompatibilityDistance, NormalisesByTheLargerGenomeFromTheGivenSizeWhenAsked) {
  NeatConfig config;
  config.normalization_min_genes = 6;                                            // b has 6 genes.
  EXPECT_DOUBLE_EQ(CompatibilityDistance(A(), B(), config), 2.0 + 5.0 + 0.125);  // n = 1.
  config.normalize_distance = true;                                              // n = 6.
  EXPECT_DOUBLE_EQ(CompatibilityDistance(A(), B(), config), 2.0 / 6 + 5.0 / 6 + 0.125);
  config.normalization_min_genes = 7;  // Both below: n = 1.
  EXPECT_DOUBLE_EQ(CompatibilityDistance(A(), B(), config), 2.0 + 5.0 + 0.125);
  config.normalization_min_genes = 6;
  config.excess_coefficient = 2.0;
  config.disjoint_coefficient = 0.5;
  config.weight_coefficient = 1.0;
  EXPECT_DOUBLE_EQ(CompatibilityDistance(A(), B(), config), 4.0 / 6 + 2.5 / 6 + 1.25);
}

std::vector<Individual> PopulationOf(const std::vector<Genome>& genomes) {
  std::vector<Individual> population;
  for (const Genome& genome : genomes)
    population.push_back(Individual{.genome = genome, .species = 99});
  return population;
}

TEST(Speciate, JoinsTheFirstCloseSpeciesAndFoundsNewOnes) {
  const Genome a = A();
  Genome a_shifted = A();
  for (ConnectionGene& gene : a_shifted.connections) gene.weight += 2.0;  // Distance 0.2.
  std::vector<Individual> population = PopulationOf({B(), a_shifted, a, B()});
  std::vector<Species> species = {{3, a, 5.0, 1}, {4, MakeGenome({}, {}), std::nullopt, 1}};
  std::uint32_t next_species_id = 5;
  Speciate(population, species, 1.0, NeatConfig{}, 7, next_species_id);

  EXPECT_EQ(population[0].species, 5U);  // Far from both: a new species.
  EXPECT_EQ(population[1].species, 3U);
  EXPECT_EQ(population[2].species, 3U);
  EXPECT_EQ(population[3].species, 5U);  // Joins the species its twin founded.
  EXPECT_EQ(next_species_id, 6U);
  ASSERT_EQ(species.size(), 2U);  // Species 4 got no members and is gone.
  EXPECT_EQ(species[0], (Species{3, a, 5.0, 1}));
  EXPECT_EQ(species[1], (Species{5, B(), std::nullopt, 7}));
}

TEST(AdjustThreshold, StepsTowardsTheTargetCountAndStaysAboveTheMinimum) {
  NeatConfig config;
  config.target_species = 5;
  config.threshold_step = 0.5;
  config.min_threshold = 0.4;
  EXPECT_DOUBLE_EQ(AdjustThreshold(2.0, 8, config), 2.5);
  EXPECT_DOUBLE_EQ(AdjustThreshold(2.0, 3, config), 1.5);
  EXPECT_DOUBLE_EQ(AdjustThreshold(2.0, 5, config), 2.0);
  EXPECT_DOUBLE_EQ(AdjustThreshold(0.6, 1, config), 0.4);
}

std::uint32_t Sum(const std::vector<std::uint32_t>& v) {
  return std::accumulate(v.begin(), v.end(), 0U);
}

TEST(SharedFitness, DividesEachSpeciesSumByItsSize) {
  // Eight members at 1 and two at 1 earn the same share: a big species is not favoured.
  const std::vector<double> shares = SharedFitness({std::vector<double>(8, 1.0), {1.0, 1.0}});
  EXPECT_EQ(shares, (std::vector<double>{1.0, 1.0}));
}

TEST(SharedFitness, RaisesEveryFitnessByTheLowestWhenItIsNegative) {
  // lowest = -2: (0 + 2) / 2 = 1, and (2 + 2) / 1 = 4.
  EXPECT_EQ(SharedFitness({{-2.0, 0.0}, {2.0}}), (std::vector<double>{1.0, 4.0}));
  // No negative fitness: nothing is raised.
  EXPECT_EQ(SharedFitness({{0.5, 1.5}, {3.0}}), (std::vector<double>{1.0, 3.0}));
}

TEST(AllotOffspring, IsProportionalToSharesByLargestRemainder) {
  // Quotas 100 * (1, 2, 3.5) / 6.5 = 15.38, 30.77, 53.85: the two left go to 53.85 and 30.77.
  const auto offspring = AllotOffspring({1.0, 2.0, 3.5}, {true, true, true}, 100, 0);
  EXPECT_EQ(offspring, (std::vector<std::uint32_t>{15, 31, 54}));
}

TEST(AllotOffspring, SumsExactlyToTheTotal) {
  Rng rng(1);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t n = 1 + rng.Below(30);
    std::vector<double> shares(n);
    std::vector<bool> eligible(n);
    for (std::size_t s = 0; s < n; ++s) {
      shares[s] = rng.Chance(0.2) ? 0.0 : rng.Uniform(0.0, 100.0);
      eligible[s] = rng.Chance(0.7);
    }
    const std::size_t keep = rng.Below(n);
    eligible[keep] = true;
    const auto total = static_cast<std::uint32_t>(1 + rng.Below(1000));
    const auto offspring = AllotOffspring(shares, eligible, total, keep);
    ASSERT_EQ(Sum(offspring), total);
    EXPECT_GE(offspring[keep], 1U);
    for (std::size_t s = 0; s < n; ++s) {
      if (!eligible[s]) {
        EXPECT_EQ(offspring[s], 0U);
      }
    }
  }
}

TEST(AllotOffspring, SharesEquallyWhenEveryShareIsZero) {
  const auto offspring = AllotOffspring({0.0, 0.0, 0.0, 0.0}, {true, true, false, true}, 100, 0);
  EXPECT_EQ(offspring, (std::vector<std::uint32_t>{34, 33, 0, 33}));
}

TEST(AllotOffspring, GivesTheKeptSpeciesOneEvenWithoutShare) {
  const auto offspring = AllotOffspring({0.0, 1.0, 1.0}, {true, true, true}, 10, 0);
  EXPECT_EQ(offspring, (std::vector<std::uint32_t>{1, 4, 5}));
}

TEST(AllotOffspring, StagnantSpeciesGetNothing) {
  const auto offspring = AllotOffspring({5.0, 1.0, 1.0}, {false, true, true}, 10, 1);
  EXPECT_EQ(offspring, (std::vector<std::uint32_t>{0, 5, 5}));
}

}  // namespace
}  // namespace ribo
