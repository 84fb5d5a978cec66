// Tests of the mutation operators and of innovation numbering.
#include "master/neat/mutation.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "common/cppn/network.h"
#include "master/neat/innovation.h"
#include "tests/master/neat/test_genomes.h"

namespace ribo {
namespace {

using testing::MakeGenome;

InnovationRecords RecordsAbove(std::uint64_t innovation, std::uint32_t node) {
  InnovationRecords records;
  records.next_innovation = innovation;
  records.next_node_id = node;
  return records;
}

TEST(InnovationRecords, SameLinkInOneGenerationGetsOneNumber) {
  InnovationRecords records = RecordsAbove(10, 4);
  EXPECT_EQ(records.Link(0, 3), 10U);
  EXPECT_EQ(records.Link(1, 3), 11U);
  EXPECT_EQ(records.Link(0, 3), 10U);
  EXPECT_EQ(records.next_innovation, 12U);
}

TEST(InnovationRecords, SameSplitInOneGenerationGetsOneNodeAndTwoNumbers) {
  InnovationRecords records = RecordsAbove(10, 4);
  const SplitNumbers first = records.Split(0, 0, 3);
  EXPECT_EQ(first, (SplitNumbers{4, 10, 11}));
  EXPECT_EQ(records.Split(0, 0, 3), first);
  EXPECT_EQ(records.Split(1, 1, 3), (SplitNumbers{5, 12, 13}));
  // The split's links count as links of this generation.
  EXPECT_EQ(records.Link(0, 4), 10U);
  EXPECT_EQ(records.Link(4, 3), 11U);
}

TEST(InnovationRecords, ANewGenerationNumbersTheSameChangeAnew) {
  InnovationRecords records = RecordsAbove(10, 4);
  records.Split(0, 0, 3);
  records.Link(1, 3);
  records.StartGeneration();
  EXPECT_EQ(records.Split(0, 0, 3), (SplitNumbers{5, 13, 14}));
  EXPECT_EQ(records.Link(1, 3), 15U);
}

TEST(AddNode, TwoGenomesSplittingTheSameLinkInAGenerationShareNumbers) {
  const Genome parent = MakeGenome({}, {{0, 0, 3, 0.7}});
  InnovationRecords records = RecordsAbove(1, 4);
  Genome a = parent;
  Genome b = parent;
  Rng rng_a(1);
  Rng rng_b(2);
  ASSERT_TRUE(AddNode(a, records, rng_a));
  ASSERT_TRUE(AddNode(b, records, rng_b));
  ASSERT_EQ(a.connections.size(), 3U);
  ASSERT_EQ(b.connections.size(), 3U);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a.connections[i].innovation, b.connections[i].innovation);
    EXPECT_EQ(a.connections[i].from, b.connections[i].from);
    EXPECT_EQ(a.connections[i].to, b.connections[i].to);
  }
  EXPECT_EQ(a.nodes.back().id, 4U);
  EXPECT_EQ(b.nodes.back().id, 4U);
}

TEST(AddNode, SplitsALinkWithWeightOneInAndTheOldWeightOut) {
  Genome genome = MakeGenome({}, {{0, 0, 3, 0.7}, {1, 1, 3, -0.2, false}});
  InnovationRecords records = RecordsAbove(2, 4);
  Rng rng(3);
  ASSERT_TRUE(AddNode(genome, records, rng));  // The only enabled link is 0 -> 3.
  ASSERT_EQ(genome.connections.size(), 4U);
  EXPECT_FALSE(genome.connections[0].enabled);
  EXPECT_EQ(genome.connections[0].weight, 0.7);
  EXPECT_EQ(genome.connections[2], (ConnectionGene{2, 0, 4, 1.0, true}));
  EXPECT_EQ(genome.connections[3], (ConnectionGene{3, 4, 3, 0.7, true}));
  ASSERT_EQ(genome.nodes.size(), 5U);
  EXPECT_EQ(genome.nodes.back().kind, NodeKind::kHidden);
  EXPECT_NE(std::find(kHiddenActivations.begin(), kHiddenActivations.end(),
                      genome.nodes.back().activation),
            kHiddenActivations.end());
}

TEST(AddNode, DrawsEveryHiddenActivation) {
  const Genome parent = MakeGenome({}, {{0, 0, 3}});
  Rng rng(4);
  std::vector<Activation> seen;
  for (int i = 0; i < 200; ++i) {
    Genome genome = parent;
    InnovationRecords records = RecordsAbove(1, 4);
    ASSERT_TRUE(AddNode(genome, records, rng));
    seen.push_back(genome.nodes.back().activation);
  }
  for (Activation a : kHiddenActivations) {
    EXPECT_NE(std::find(seen.begin(), seen.end(), a), seen.end()) << ActivationName(a);
  }
  EXPECT_EQ(std::find(seen.begin(), seen.end(), Activation::kIdentity), seen.end());
}

TEST(AddNode, RefusesAGenomeWithoutEnabledLinks) {
  Genome genome = MakeGenome({}, {{0, 0, 3, 1.0, false}});
  const Genome before = genome;
  InnovationRecords records = RecordsAbove(1, 4);
  Rng rng(5);
  EXPECT_FALSE(AddNode(genome, records, rng));
  EXPECT_EQ(genome, before);
}

TEST(WouldCreateCycle, SeesPathsThroughDisabledLinks) {
  // 0 -> 4 -> 5 -> 3, with 4 -> 5 disabled.
  const Genome genome = MakeGenome({4, 5}, {{0, 0, 4}, {1, 4, 5, 1.0, false}, {2, 5, 3}});
  EXPECT_TRUE(WouldCreateCycle(genome, 5, 4));
  EXPECT_TRUE(WouldCreateCycle(genome, 4, 4));
  EXPECT_FALSE(WouldCreateCycle(genome, 4, 3));
  EXPECT_FALSE(WouldCreateCycle(genome, 0, 5));
}

TEST(AddLink, RefusesTheOnlyRemainingLinkWhenItWouldCloseACycle) {
  // Every feed-forward pair is linked; only 5 -> 4 (a cycle) and pairs into inputs remain.
  Genome genome = MakeGenome({4, 5}, {{0, 0, 3},
                                      {1, 1, 3},
                                      {2, 2, 3},
                                      {3, 0, 4},
                                      {4, 1, 4},
                                      {5, 2, 4},
                                      {6, 4, 5},
                                      {7, 0, 5},
                                      {8, 1, 5},
                                      {9, 2, 5},
                                      {10, 5, 3},
                                      {11, 4, 3}});
  const Genome before = genome;
  InnovationRecords records = RecordsAbove(12, 6);
  Rng rng(6);
  EXPECT_FALSE(AddLink(genome, records, NeatConfig{}, rng));
  EXPECT_EQ(genome, before);
}

TEST(AddLink, KeepsRandomGenomesFeedForward) {
  const NeatConfig config;
  Rng rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    Genome genome = MakeGenome({}, {{0, 0, 3}, {1, 1, 3}, {2, 2, 3}});
    InnovationRecords records = RecordsAbove(3, 4);
    for (int step = 0; step < 30; ++step) {
      if (rng.Chance(0.3)) {
        AddNode(genome, records, rng);
      } else {
        AddLink(genome, records, config, rng);
      }
      // Acyclic with every link enabled, as crossover may enable them.
      Genome all = genome;
      for (ConnectionGene& gene : all.connections) gene.enabled = true;
      const Result<Network> network = Network::Compile(all);
      ASSERT_TRUE(network.ok()) << network.error();
      ASSERT_TRUE(std::is_sorted(genome.connections.begin(), genome.connections.end(),
                                 [](const ConnectionGene& a, const ConnectionGene& b) {
                                   return a.innovation < b.innovation;
                                 }));
    }
  }
}

TEST(AddLink, AddsAnUnlinkedPairWithANewNumber) {
  Genome genome = MakeGenome({}, {{0, 0, 3}, {1, 2, 3}});
  InnovationRecords records = RecordsAbove(2, 4);
  Rng rng(8);
  ASSERT_TRUE(AddLink(genome, records, NeatConfig{}, rng));  // The only pair left: 1 -> 3.
  ASSERT_EQ(genome.connections.size(), 3U);
  EXPECT_EQ(genome.connections[2].innovation, 2U);
  EXPECT_EQ(genome.connections[2].from, 1U);
  EXPECT_EQ(genome.connections[2].to, 3U);
  EXPECT_LE(std::fabs(genome.connections[2].weight), NeatConfig{}.new_weight_range);
}

TEST(MutateWeights, PerturbsReplacesAndClamps) {
  NeatConfig config;
  config.weight_limit = 2.0;
  config.weight_perturbation_sd = 1000.0;
  config.weight_replacement_probability = 0.0;
  Genome genome = MakeGenome({}, {{0, 0, 3, 0.5}, {1, 1, 3, -0.5}, {2, 2, 3, 0.0}});
  Rng rng(9);
  MutateWeights(genome, config, rng);
  for (const ConnectionGene& gene : genome.connections) {
    EXPECT_EQ(std::fabs(gene.weight), 2.0);  // sd 1000 pushes every weight to the limit.
  }
  config.weight_replacement_probability = 1.0;
  config.new_weight_range = 0.25;
  MutateWeights(genome, config, rng);
  for (const ConnectionGene& gene : genome.connections) EXPECT_LE(std::fabs(gene.weight), 0.25);
}

TEST(MutateAsexual, DrawsEachMutationWithItsProbability) {
  // Two inputs and a bias, one output linked only from the bias: links can always be added.
  const Genome parent = MakeGenome({}, {{0, 2, 3, 0.5}});
  const NeatConfig config;  // 0.75 weights, 0.05 node, 0.1 link.
  Rng rng(31);
  const int n = 4000;
  int weights = 0;
  int nodes = 0;
  int links = 0;
  for (int i = 0; i < n; ++i) {
    InnovationRecords records = RecordsAbove(1, 4);
    Genome child = parent;
    MutateAsexual(child, records, config, rng);
    weights += child.connections[0].weight != parent.connections[0].weight;
    const bool node = child.nodes.size() > parent.nodes.size();
    nodes += node;
    links += child.connections.size() > parent.connections.size() + (node ? 2 : 0);
  }
  const auto sd = [n](double p) { return std::sqrt(p * (1 - p) / n); };
  EXPECT_NEAR(weights / double{n}, 0.75, 4 * sd(0.75));
  EXPECT_NEAR(nodes / double{n}, 0.05, 4 * sd(0.05));
  EXPECT_NEAR(links / double{n}, 0.1, 4 * sd(0.1));
}

}  // namespace
}  // namespace ribo
