// Tests of gene alignment in crossover.
#include "master/neat/crossover.h"

#include <gtest/gtest.h>

#include "tests/master/neat/test_genomes.h"

namespace ribo {
namespace {

using testing::MakeGenome;

// Fitter: innovations 0 1 2 4 6; other: 0 1 3 5 7 8.
Genome Fitter() {
  return MakeGenome(
      {4, 5}, {{0, 0, 3, 1.0}, {1, 1, 3, 1.0}, {2, 2, 3, 1.0}, {4, 0, 4, 1.0}, {6, 4, 3, 1.0}});
}
Genome Other() {
  return MakeGenome({6}, {{0, 0, 3, -1.0},
                          {1, 1, 3, -1.0},
                          {3, 1, 6, -1.0},
                          {5, 6, 3, -1.0},
                          {7, 2, 6, -1.0},
                          {8, 0, 6, -1.0}});
}

TEST(Crossover, TakesDisjointAndExcessGenesAndNodesFromTheFitterParent) {
  Rng rng(1);
  const Genome child = Crossover(Fitter(), Other(), 0.25, rng);
  ASSERT_EQ(child.connections.size(), 5U);
  const std::vector<std::uint64_t> expected = {0, 1, 2, 4, 6};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(child.connections[i].innovation, expected[i]);
  }
  EXPECT_EQ(child.nodes, Fitter().nodes);
  // Genes only the fitter parent has keep their weight.
  EXPECT_EQ(child.connections[2].weight, 1.0);
  EXPECT_EQ(child.connections[3].weight, 1.0);
  EXPECT_EQ(child.connections[4].weight, 1.0);
}

TEST(Crossover, MatchingGenesTakeTheirWeightFromEitherParent) {
  Rng rng(2);
  int from_other = 0;
  const int trials = 1000;
  for (int i = 0; i < trials; ++i) {
    const Genome child = Crossover(Fitter(), Other(), 0.25, rng);
    if (child.connections[0].weight == -1.0) ++from_other;
  }
  EXPECT_GT(from_other, trials * 4 / 10);
  EXPECT_LT(from_other, trials * 6 / 10);
}

TEST(Crossover, ReenablesAGeneDisabledInAParentWithItsProbability) {
  Genome fitter = Fitter();
  Genome other = Other();
  other.connections[1].enabled = false;   // Matching gene 1, disabled in the other parent.
  fitter.connections[3].enabled = false;  // Disjoint gene 4, disabled in the fitter parent.
  Rng rng(3);
  int matching_enabled = 0;
  int disjoint_enabled = 0;
  const int trials = 4000;
  for (int i = 0; i < trials; ++i) {
    const Genome child = Crossover(fitter, other, 0.25, rng);
    matching_enabled += child.connections[1].enabled;
    disjoint_enabled += child.connections[3].enabled;
    EXPECT_TRUE(child.connections[0].enabled);  // Enabled in both: stays enabled.
  }
  EXPECT_NEAR(matching_enabled / static_cast<double>(trials), 0.25, 0.03);
  EXPECT_NEAR(disjoint_enabled / static_cast<double>(trials), 0.25, 0.03);

  const Genome never = Crossover(fitter, other, 0.0, rng);
  EXPECT_FALSE(never.connections[1].enabled);
  EXPECT_FALSE(never.connections[3].enabled);
}

TEST(Crossover, KeepsTheFitterParentsId) {
  Genome fitter = Fitter();
  fitter.id = 42;
  Rng rng(4);
  EXPECT_EQ(Crossover(fitter, Other(), 0.25, rng).id, 42U);
}

}  // namespace
}  // namespace ribo
