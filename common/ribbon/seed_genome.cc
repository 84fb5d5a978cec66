// The seed CPPN.
#include "common/ribbon/seed_genome.h"

namespace ribo {

Genome RibbonSeedGenome(bool variable_length, double weight) {
  Genome genome;
  genome.nodes = {{kNodeX, NodeKind::kInput, Activation::kIdentity},
                  {kNodeD, NodeKind::kInput, Activation::kIdentity},
                  {kNodeBias, NodeKind::kBias, Activation::kIdentity}};
  std::vector<std::uint32_t> outputs = {kNodeUpDown, kNodeLeftRight};
  if (variable_length) outputs.push_back(kNodeLength);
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
