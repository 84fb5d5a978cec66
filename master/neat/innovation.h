// InnovationRecords: the historical markings of NEAT. Each structural change made in a
// generation gets its numbers once; the same change made again in that generation reuses them.
#pragma once

#include <cstdint>
#include <map>
#include <utility>

namespace ribo {

// The numbers given to the split of one connection: the new node and its two links.
struct SplitNumbers {
  std::uint32_t node = 0;
  std::uint64_t in_innovation = 0;   // from -> node.
  std::uint64_t out_innovation = 0;  // node -> to.

  bool operator==(const SplitNumbers&) const = default;
};

struct InnovationRecords {
  // This generation's changes. Ordered maps, so that iteration (and serialisation) is
  // deterministic.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint64_t> links;  // (from, to).
  std::map<std::uint64_t, SplitNumbers> splits;  // By the split connection's innovation.
  std::uint64_t next_innovation = 0;             // Above every innovation number in use.
  std::uint32_t next_node_id = 0;                // Above every node id in use.

  // The innovation number of a link from -> to added in this generation: the number given
  // to it earlier in the generation, or a new one.
  std::uint64_t Link(std::uint32_t from, std::uint32_t to);

  // The numbers for splitting connection `innovation` (from -> to) in this generation: those
  // given earlier in the generation, or a new node id and two new innovation numbers. The
  // two new links are recorded as links too.
  SplitNumbers Split(std::uint64_t innovation, std::uint32_t from, std::uint32_t to);

  // Forgets this generation's changes; the counters go on.
  void StartGeneration();

  bool operator==(const InnovationRecords&) const = default;
};

}  // namespace ribo
