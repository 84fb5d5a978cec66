// Compiling genomes into feed-forward networks: order, validation, activation.
#include "common/cppn/network.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ribo {
namespace {

using ::testing::HasSubstr;

NodeGene Node(std::uint32_t id, NodeKind kind, Activation a = Activation::kIdentity) {
  return {id, kind, a};
}

// Two inputs (0, 1), bias 2, output 3; hidden nodes get ids out of topological order.
Genome ChainGenome() {
  Genome g;
  g.nodes = {Node(0, NodeKind::kInput),
             Node(1, NodeKind::kInput),
             Node(2, NodeKind::kBias),
             Node(3, NodeKind::kOutput, Activation::kIdentity),
             Node(9, NodeKind::kHidden, Activation::kIdentity),
             Node(5, NodeKind::kHidden, Activation::kAbs)};
  // x0 -> 9 -> 5 -> 3: node 9 must be computed before node 5 although its id is larger.
  g.connections = {{1, 0, 9, 2.0, true},
                   {2, 9, 5, -1.0, true},
                   {3, 5, 3, 1.0, true},
                   {4, 2, 3, 0.25, true},
                   {5, 1, 3, 100.0, false}};
  return g;
}

double ActivateOne(Network& net, double x0, double x1) {
  const double in[2] = {x0, x1};
  double out[1] = {0};
  net.Activate(in, out);
  return out[0];
}

TEST(Network, EvaluatesInTopologicalOrderNotIdOrder) {
  Result<Network> net = Network::Compile(ChainGenome());
  ASSERT_TRUE(net.ok()) << net.error();
  EXPECT_EQ(net->num_inputs(), 2u);
  EXPECT_EQ(net->num_outputs(), 1u);
  // out = |(-1) * (2 * x0)| + 0.25 * bias; the disabled link from x1 contributes nothing.
  EXPECT_DOUBLE_EQ(ActivateOne(net.value(), 1.5, 7.0), 3.25);
  EXPECT_DOUBLE_EQ(ActivateOne(net.value(), -0.5, 7.0), 1.25);
}

TEST(Network, OutputsFollowNodeIdOrder) {
  Genome g;
  g.nodes = {Node(0, NodeKind::kInput), Node(1, NodeKind::kBias), Node(7, NodeKind::kOutput),
             Node(4, NodeKind::kOutput)};
  g.connections = {{0, 0, 7, 1.0, true}, {1, 1, 4, 1.0, true}};
  Result<Network> net = Network::Compile(g);
  ASSERT_TRUE(net.ok()) << net.error();
  const double in[1] = {5.0};
  double out[2] = {};
  net.value().Activate(in, out);
  EXPECT_DOUBLE_EQ(out[0], 1.0);  // Node 4: the bias.
  EXPECT_DOUBLE_EQ(out[1], 5.0);  // Node 7: the input.
}

TEST(Network, OutputSlopeAppliesToOutputNodesOnly) {
  // x -> hidden sigmoid -> output bipolar sigmoid, and x -> a second bipolar output.
  Genome g;
  g.nodes = {Node(0, NodeKind::kInput), Node(1, NodeKind::kBias),
             Node(2, NodeKind::kOutput, Activation::kBipolarSigmoid),
             Node(3, NodeKind::kOutput, Activation::kBipolarSigmoid),
             Node(4, NodeKind::kHidden, Activation::kSigmoid)};
  g.connections = {{0, 0, 4, 1.0, true}, {1, 4, 2, 0.5, true}, {2, 0, 3, 0.25, true}};
  Result<Network> net = Network::Compile(g);
  ASSERT_TRUE(net.ok()) << net.error();
  ASSERT_EQ(net->output_nodes().size(), 2u);
  EXPECT_EQ(net->output_nodes()[1].id, 3u);
  const double x = 0.3;
  const double in[1] = {x};
  double out[2] = {};
  net.value().Activate(in, out, 2.0);
  const double hidden = 1.0 / (1.0 + std::exp(-4.9 * x));  // Hidden: NEAT's slope regardless.
  EXPECT_DOUBLE_EQ(out[0], 2.0 / (1.0 + std::exp(-2.0 * 0.5 * hidden)) - 1.0);
  EXPECT_DOUBLE_EQ(out[1], 2.0 / (1.0 + std::exp(-2.0 * 0.25 * x)) - 1.0);
  net.value().Activate(in, out);
  EXPECT_DOUBLE_EQ(out[1], 2.0 / (1.0 + std::exp(-4.9 * 0.25 * x)) - 1.0);
}

TEST(Network, RejectsACycleNamingAGeneOnIt) {
  Genome g = ChainGenome();
  g.connections.push_back({6, 5, 9, 1.0, true});  // 9 -> 5 -> 9.
  Result<Network> net = Network::Compile(g);
  ASSERT_FALSE(net.ok());
  EXPECT_THAT(net.error(), HasSubstr("closes a cycle"));
  EXPECT_TRUE(net.error().find("connection gene 6 (5 -> 9)") != std::string::npos ||
              net.error().find("connection gene 2 (9 -> 5)") != std::string::npos)
      << net.error();
}

TEST(Network, RejectsASelfLoop) {
  Genome g = ChainGenome();
  g.connections.push_back({6, 5, 5, 1.0, true});
  Result<Network> net = Network::Compile(g);
  ASSERT_FALSE(net.ok());
  EXPECT_THAT(net.error(), HasSubstr("connection gene 6 (5 -> 5) closes a cycle"));
}

TEST(Network, ADisabledConnectionMayCloseACycle) {
  Genome g = ChainGenome();
  g.connections.push_back({6, 5, 9, 1.0, false});
  EXPECT_TRUE(Network::Compile(g).ok());
}

TEST(Network, RejectsDanglingReference) {
  Genome g = ChainGenome();
  g.connections.push_back({6, 5, 42, 1.0, false});
  Result<Network> net = Network::Compile(g);
  ASSERT_FALSE(net.ok());
  EXPECT_THAT(net.error(), HasSubstr("connection gene 6 (5 -> 42) refers to node 42"));
}

TEST(Network, RejectsNonFiniteWeight) {
  Genome g = ChainGenome();
  g.connections[1].weight = std::numeric_limits<double>::quiet_NaN();
  Result<Network> net = Network::Compile(g);
  ASSERT_FALSE(net.ok());
  EXPECT_THAT(net.error(), HasSubstr("connection gene 2 (9 -> 5) has a non-finite weight"));
}

TEST(Network, RejectsLinkIntoAnInput) {
  Genome g = ChainGenome();
  g.connections.push_back({6, 5, 1, 1.0, true});
  Result<Network> net = Network::Compile(g);
  ASSERT_FALSE(net.ok());
  EXPECT_THAT(net.error(), HasSubstr("connection gene 6 (5 -> 1) ends at an input or bias node"));
}

TEST(Network, RejectsRepeatedIds) {
  Genome g = ChainGenome();
  g.nodes.push_back(Node(5, NodeKind::kHidden));
  EXPECT_THAT(Network::Compile(g).error(), HasSubstr("node gene 5 appears more than once"));
  g = ChainGenome();
  g.connections.push_back({3, 1, 5, 1.0, true});
  EXPECT_THAT(Network::Compile(g).error(), HasSubstr("connection gene 3 (1 -> 5): innovation"));
}

TEST(Network, UnconnectedHiddenNodeOutputsActivationOfZero) {
  Genome g;
  g.nodes = {Node(0, NodeKind::kInput), Node(1, NodeKind::kHidden, Activation::kCos),
             Node(2, NodeKind::kOutput, Activation::kIdentity)};
  g.connections = {{0, 1, 2, 2.0, true}};
  Result<Network> net = Network::Compile(g);
  ASSERT_TRUE(net.ok()) << net.error();
  const double in[1] = {3.0};
  double out[1] = {};
  net.value().Activate(in, out);
  EXPECT_DOUBLE_EQ(out[0], 2.0);  // cos(0) * 2.
}

}  // namespace
}  // namespace ribo
