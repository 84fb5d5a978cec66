// Genome: a CPPN as NEAT evolves it, node genes and connection genes with historical markings.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/cppn/activation.h"

namespace ribo {

enum class NodeKind : std::uint8_t { kInput, kBias, kHidden, kOutput };

struct NodeGene {
  std::uint32_t id = 0;
  NodeKind kind = NodeKind::kHidden;
  Activation activation = Activation::kSigmoid;

  bool operator==(const NodeGene&) const = default;
};

struct ConnectionGene {
  std::uint64_t innovation = 0;  // Historical marking: the structural change that made it.
  std::uint32_t from = 0;        // Node id.
  std::uint32_t to = 0;          // Node id.
  double weight = 0.0;
  bool enabled = true;

  bool operator==(const ConnectionGene&) const = default;
};

// Inputs and outputs are matched to a domain's values by the order of their node ids.
struct Genome {
  std::uint64_t id = 0;
  std::vector<NodeGene> nodes;
  std::vector<ConnectionGene> connections;

  bool operator==(const Genome&) const = default;
};

// "connection gene 7 (3 -> 5)", for error messages that name a gene.
std::string DescribeConnection(const ConnectionGene& gene);

}  // namespace ribo
