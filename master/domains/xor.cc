// XOR fitness and success.
#include "master/domains/xor.h"

#include <array>
#include <cmath>

#include "common/cppn/network.h"

namespace ribo {

Genome XorSeedGenome() {
  Genome genome;
  genome.nodes = {{0, NodeKind::kInput, Activation::kIdentity},
                  {1, NodeKind::kInput, Activation::kIdentity},
                  {2, NodeKind::kBias, Activation::kIdentity},
                  {3, NodeKind::kOutput, Activation::kSigmoid}};
  for (std::uint32_t from = 0; from < 3; ++from) {
    genome.connections.push_back({from, from, 3, 0.0, true});
  }
  return genome;
}

Result<Score> ScoreXor(const Genome& genome) {
  Result<Network> network = Network::Compile(genome);
  if (!network) return network.failure();
  if (network->num_inputs() != 2 || network->num_outputs() != 1) {
    return Error{"an XOR network needs 2 inputs and 1 output"};
  }
  struct Case {
    std::array<double, 2> inputs;
    double target;
  };
  constexpr std::array<Case, 4> kCases = {{{{0, 0}, 0}, {{0, 1}, 1}, {{1, 0}, 1}, {{1, 1}, 0}}};
  double error = 0.0;
  bool solved = true;
  for (const Case& c : kCases) {
    std::array<double, 1> output{};
    network.value().Activate(c.inputs, output);
    error += std::fabs(output[0] - c.target);
    solved = solved && (c.target > 0.5 ? output[0] > 0.5 : output[0] < 0.5);
  }
  return Score{(4.0 - error) * (4.0 - error), solved};
}

Problem XorProblem() { return {XorSeedGenome(), ScoreXor}; }

}  // namespace ribo
