// Genome validation, topological ordering and activation of a feed-forward CPPN.
#include "common/cppn/network.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <queue>
#include <set>
#include <string>

namespace ribo {
namespace {

using NodeMap = std::map<std::uint32_t, const NodeGene*>;

// Finds an enabled connection that closes a cycle among `stuck` nodes (those Kahn's algorithm
// could not order), by depth-first search for a back edge.
const ConnectionGene* FindCycleGene(const std::vector<const ConnectionGene*>& enabled,
                                    const std::set<std::uint32_t>& stuck) {
  std::map<std::uint32_t, std::vector<const ConnectionGene*>> out;
  for (const ConnectionGene* gene : enabled) {
    if (stuck.contains(gene->from) && stuck.contains(gene->to)) out[gene->from].push_back(gene);
  }
  enum class Mark { kNew, kActive, kDone };
  std::map<std::uint32_t, Mark> mark;
  const ConnectionGene* found = nullptr;
  std::function<void(std::uint32_t)> visit = [&](std::uint32_t node) {
    mark[node] = Mark::kActive;
    for (const ConnectionGene* gene : out[node]) {
      if (found) return;
      const Mark m = mark[gene->to];
      if (m == Mark::kActive) {
        found = gene;
        return;
      }
      if (m == Mark::kNew) visit(gene->to);
    }
    mark[node] = Mark::kDone;
  };
  for (std::uint32_t node : stuck) {
    if (found) break;
    if (mark[node] == Mark::kNew) visit(node);
  }
  return found;
}

}  // namespace

Result<Network> Network::Compile(const Genome& genome) {
  NodeMap nodes;
  for (const NodeGene& node : genome.nodes) {
    if (!nodes.emplace(node.id, &node).second) {
      return Error{"node gene " + std::to_string(node.id) + " appears more than once"};
    }
  }

  std::set<std::uint64_t> innovations;
  std::vector<const ConnectionGene*> enabled;
  for (const ConnectionGene& gene : genome.connections) {
    if (!innovations.insert(gene.innovation).second) {
      return Error{DescribeConnection(gene) + ": innovation number appears more than once"};
    }
    for (std::uint32_t end : {gene.from, gene.to}) {
      if (!nodes.contains(end)) {
        return Error{DescribeConnection(gene) + " refers to node " + std::to_string(end) +
                     ", which the genome does not have"};
      }
    }
    const NodeKind target = nodes.at(gene.to)->kind;
    if (target == NodeKind::kInput || target == NodeKind::kBias) {
      return Error{DescribeConnection(gene) + " ends at an input or bias node"};
    }
    if (!std::isfinite(gene.weight)) {
      return Error{DescribeConnection(gene) + " has a non-finite weight (" +
                   std::to_string(gene.weight) + ")"};
    }
    if (gene.enabled) enabled.push_back(&gene);
  }
  std::stable_sort(enabled.begin(), enabled.end(),
                   [](const ConnectionGene* a, const ConnectionGene* b) {
                     return a->innovation < b->innovation;
                   });

  Network net;
  std::map<std::uint32_t, std::uint32_t> slot_of;
  for (NodeKind kind : {NodeKind::kInput, NodeKind::kBias}) {
    for (const auto& [id, node] : nodes) {
      if (node->kind == kind) slot_of[id] = static_cast<std::uint32_t>(slot_of.size());
    }
  }
  net.num_inputs_ =
      static_cast<std::size_t>(std::count_if(nodes.begin(), nodes.end(), [](const auto& entry) {
        return entry.second->kind == NodeKind::kInput;
      }));
  net.num_bias_ = slot_of.size() - net.num_inputs_;

  // Kahn's algorithm over the computed nodes, always taking the ready node of lowest id.
  std::map<std::uint32_t, int> pending;  // Incoming links from computed nodes not yet ordered.
  std::map<std::uint32_t, std::vector<const ConnectionGene*>> incoming;
  std::map<std::uint32_t, std::vector<const ConnectionGene*>> outgoing;
  for (const auto& [id, node] : nodes) {
    if (node->kind == NodeKind::kHidden || node->kind == NodeKind::kOutput) pending[id] = 0;
  }
  for (const ConnectionGene* gene : enabled) {
    incoming[gene->to].push_back(gene);
    outgoing[gene->from].push_back(gene);
    if (!slot_of.contains(gene->from)) ++pending[gene->to];
  }
  std::priority_queue<std::uint32_t, std::vector<std::uint32_t>, std::greater<>> ready;
  for (const auto& [id, count] : pending) {
    if (count == 0) ready.push(id);
  }
  while (!ready.empty()) {
    const std::uint32_t id = ready.top();
    ready.pop();
    const auto slot = static_cast<std::uint32_t>(slot_of.size());
    slot_of[id] = slot;
    Unit unit{slot, nodes.at(id)->activation, static_cast<std::uint32_t>(net.links_.size()), 0};
    for (const ConnectionGene* gene : incoming[id]) {
      net.links_.push_back(Link{slot_of.at(gene->from), gene->weight});
    }
    unit.end_link = static_cast<std::uint32_t>(net.links_.size());
    net.units_.push_back(unit);
    for (const ConnectionGene* gene : outgoing[id]) {
      if (--pending[gene->to] == 0) ready.push(gene->to);
    }
  }
  if (slot_of.size() != nodes.size()) {
    std::set<std::uint32_t> stuck;
    for (const auto& [id, node] : nodes) {
      if (!slot_of.contains(id)) stuck.insert(id);
    }
    const ConnectionGene* gene = FindCycleGene(enabled, stuck);
    return Error{(gene ? DescribeConnection(*gene) : std::string("a connection gene")) +
                 " closes a cycle; CPPNs must be feed-forward"};
  }

  for (const auto& [id, node] : nodes) {
    if (node->kind == NodeKind::kOutput) net.output_slots_.push_back(slot_of.at(id));
  }
  net.values_.assign(nodes.size(), 0.0);
  return net;
}

void Network::Activate(std::span<const double> inputs, std::span<double> outputs) {
  std::copy(inputs.begin(), inputs.end(), values_.begin());
  std::fill_n(values_.begin() + static_cast<std::ptrdiff_t>(num_inputs_), num_bias_, 1.0);
  for (const Unit& unit : units_) {
    double sum = 0.0;
    for (std::uint32_t i = unit.first_link; i < unit.end_link; ++i) {
      sum += links_[i].weight * values_[links_[i].source];
    }
    values_[unit.slot] = ribo::Activate(unit.activation, sum);
  }
  for (std::size_t i = 0; i < output_slots_.size(); ++i) outputs[i] = values_[output_slots_[i]];
}

}  // namespace ribo
