// Assignment and reuse of innovation numbers and node ids within a generation.
#include "master/neat/innovation.h"

namespace ribo {

std::uint64_t InnovationRecords::Link(std::uint32_t from, std::uint32_t to) {
  const auto [it, added] = links.try_emplace({from, to}, next_innovation);
  if (added) ++next_innovation;
  return it->second;
}

SplitNumbers InnovationRecords::Split(std::uint64_t innovation, std::uint32_t from,
                                      std::uint32_t to) {
  const auto found = splits.find(innovation);
  if (found != splits.end()) return found->second;
  const SplitNumbers numbers{next_node_id++, next_innovation, next_innovation + 1};
  next_innovation += 2;
  splits.emplace(innovation, numbers);
  links.emplace(std::pair{from, numbers.node}, numbers.in_innovation);
  links.emplace(std::pair{numbers.node, to}, numbers.out_innovation);
  return numbers;
}

void InnovationRecords::StartGeneration() {
  links.clear();
  splits.clear();
}

}  // namespace ribo
