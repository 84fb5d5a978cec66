// The seed CPPN.
#include "common/ribbon/seed_genome.h"

namespace ribo {

Genome RibbonSeedGenome(bool variable_length, double weight, Controller controller) {
  Genome genome;
  genome.nodes = {{kNodeX, NodeKind::kInput, Activation::kIdentity},
                  {kNodeD, NodeKind::kInput, Activation::kIdentity},
                  {kNodeBias, NodeKind::kBias, Activation::kIdentity}};
  std::vector<std::uint32_t> outputs = {kNodeUpDown, kNodeLeftRight};
  if (variable_length) outputs.push_back(kNodeLength);
  if (controller == Controller::kCppnPhase) {
    const std::uint32_t phase = outputs.back() + 1;
    outputs.insert(outputs.end(), {phase, phase + 1});
  }
  std::uint64_t innovation = 0;
  for (std::uint32_t out : outputs) {
    genome.nodes.push_back({out, NodeKind::kOutput, Activation::kBipolarSigmoid});
    for (std::uint32_t in : {kNodeD, kNodeBias}) {
      genome.connections.push_back({innovation++, in, out, weight, true});
    }
  }
  return genome;
}

}  // namespace ribo
