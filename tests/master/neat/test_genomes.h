// Hand-made genomes for the NEAT tests.
#pragma once

#include <cstdint>
#include <initializer_list>

#include "common/cppn/genome.h"

namespace ribo::testing {

struct Link {
  std::uint64_t innovation;
  std::uint32_t from;
  std::uint32_t to;
  double weight = 1.0;
  bool enabled = true;
};

// Nodes 0, 1 inputs, 2 bias, 3 a sigmoid output, then `hidden` (sigmoid), and `links`.
inline Genome MakeGenome(std::initializer_list<std::uint32_t> hidden,
                         std::initializer_list<Link> links) {
  Genome genome;
  genome.nodes = {{0, NodeKind::kInput, Activation::kIdentity},
                  {1, NodeKind::kInput, Activation::kIdentity},
                  {2, NodeKind::kBias, Activation::kIdentity},
                  {3, NodeKind::kOutput, Activation::kSigmoid}};
  for (std::uint32_t id : hidden) genome.nodes.push_back({id, NodeKind::kHidden});
  for (const Link& link : links) {
    genome.connections.push_back({link.innovation, link.from, link.to, link.weight, link.enabled});
  }
  return genome;
}

}  // namespace ribo::testing
