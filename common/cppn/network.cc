// Genome validation, topological ordering and activation of a feed-forward CPPN.
#include "common/cppn/network.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <queue>
#include <set>
#include <string>

namespace ribo {
namespace {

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
  // Nodes by id; a node's position in this order indexes every per-node array below. Compiling
  // happens once per robot in the master, so it avoids node-based containers.
  const std::size_t n = genome.nodes.size();
  std::vector<const NodeGene*> nodes(n);
  for (std::size_t i = 0; i < n; ++i) nodes[i] = &genome.nodes[i];
  std::sort(nodes.begin(), nodes.end(),
            [](const NodeGene* a, const NodeGene* b) { return a->id < b->id; });
  for (std::size_t i = 1; i < n; ++i) {
    if (nodes[i]->id == nodes[i - 1]->id) {
      return Error{"node gene " + std::to_string(nodes[i]->id) + " appears more than once"};
    }
  }
  constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
  const auto position = [&](std::uint32_t id) -> std::uint32_t {
    const auto it =
        std::lower_bound(nodes.begin(), nodes.end(), id,
                         [](const NodeGene* node, std::uint32_t v) { return node->id < v; });
    return it != nodes.end() && (*it)->id == id ? static_cast<std::uint32_t>(it - nodes.begin())
                                                : kNone;
  };

  std::vector<std::uint64_t> innovations;
  innovations.reserve(genome.connections.size());
  for (const ConnectionGene& gene : genome.connections) innovations.push_back(gene.innovation);
  std::sort(innovations.begin(), innovations.end());
  if (std::adjacent_find(innovations.begin(), innovations.end()) != innovations.end()) {
    std::set<std::uint64_t> seen;  // Name the first repeat in genome order.
    for (const ConnectionGene& gene : genome.connections) {
      if (!seen.insert(gene.innovation).second) {
        return Error{DescribeConnection(gene) + ": innovation number appears more than once"};
      }
    }
  }

  struct Edge {
    const ConnectionGene* gene;
    std::uint32_t from;  // Positions.
    std::uint32_t to;
  };
  std::vector<Edge> enabled;
  for (const ConnectionGene& gene : genome.connections) {
    const std::uint32_t from = position(gene.from);
    const std::uint32_t to = position(gene.to);
    for (const auto& [end, at] : {std::pair{gene.from, from}, std::pair{gene.to, to}}) {
      if (at == kNone) {
        return Error{DescribeConnection(gene) + " refers to node " + std::to_string(end) +
                     ", which the genome does not have"};
      }
    }
    const NodeKind target = nodes[to]->kind;
    if (target == NodeKind::kInput || target == NodeKind::kBias) {
      return Error{DescribeConnection(gene) + " ends at an input or bias node"};
    }
    if (!std::isfinite(gene.weight)) {
      return Error{DescribeConnection(gene) + " has a non-finite weight (" +
                   std::to_string(gene.weight) + ")"};
    }
    if (gene.enabled) enabled.push_back(Edge{&gene, from, to});
  }
  std::stable_sort(enabled.begin(), enabled.end(), [](const Edge& a, const Edge& b) {
    return a.gene->innovation < b.gene->innovation;
  });

  Network net;
  std::vector<std::uint32_t> slot_of(n, kNone);
  std::uint32_t slots = 0;
  for (NodeKind kind : {NodeKind::kInput, NodeKind::kBias}) {
    for (std::size_t i = 0; i < n; ++i) {
      if (nodes[i]->kind == kind) slot_of[i] = slots++;
    }
    if (kind == NodeKind::kInput) net.num_inputs_ = slots;
  }
  net.num_bias_ = slots - net.num_inputs_;

  // Incoming and outgoing links per node, each list in innovation order (compressed rows).
  const auto rows = [&](auto end_of) {
    std::vector<std::uint32_t> start(n + 1, 0);
    for (const Edge& e : enabled) ++start[end_of(e) + 1];
    for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    std::vector<std::uint32_t> list(enabled.size());
    for (std::uint32_t e = 0; e < enabled.size(); ++e) list[fill[end_of(enabled[e])]++] = e;
    return std::pair{std::move(start), std::move(list)};
  };
  const auto [in_start, in_list] = rows([](const Edge& e) { return e.to; });
  const auto [out_start, out_list] = rows([](const Edge& e) { return e.from; });

  // Kahn's algorithm over the computed nodes, always taking the ready node of lowest id.
  std::vector<int> pending(n, 0);  // Incoming links from computed nodes not yet ordered.
  for (const Edge& e : enabled) {
    if (slot_of[e.from] == kNone) ++pending[e.to];
  }
  std::priority_queue<std::uint32_t, std::vector<std::uint32_t>, std::greater<>> ready;
  for (std::uint32_t i = 0; i < n; ++i) {
    const NodeKind kind = nodes[i]->kind;
    if ((kind == NodeKind::kHidden || kind == NodeKind::kOutput) && pending[i] == 0) ready.push(i);
  }
  while (!ready.empty()) {
    const std::uint32_t i = ready.top();
    ready.pop();
    slot_of[i] = slots++;
    Unit unit{slot_of[i], nodes[i]->activation, nodes[i]->kind == NodeKind::kOutput,
              static_cast<std::uint32_t>(net.links_.size()), 0};
    for (std::uint32_t k = in_start[i]; k < in_start[i + 1]; ++k) {
      const Edge& e = enabled[in_list[k]];
      net.links_.push_back(Link{slot_of[e.from], e.gene->weight});
    }
    unit.end_link = static_cast<std::uint32_t>(net.links_.size());
    net.units_.push_back(unit);
    for (std::uint32_t k = out_start[i]; k < out_start[i + 1]; ++k) {
      const std::uint32_t to = enabled[out_list[k]].to;
      if (--pending[to] == 0) ready.push(to);
    }
  }
  if (slots != n) {
    std::set<std::uint32_t> stuck;
    for (std::size_t i = 0; i < n; ++i) {
      if (slot_of[i] == kNone) stuck.insert(nodes[i]->id);
    }
    std::vector<const ConnectionGene*> genes;
    for (const Edge& e : enabled) genes.push_back(e.gene);
    const ConnectionGene* gene = FindCycleGene(genes, stuck);
    return Error{(gene ? DescribeConnection(*gene) : std::string("a connection gene")) +
                 " closes a cycle; CPPNs must be feed-forward"};
  }

  for (std::size_t i = 0; i < n; ++i) {
    if (nodes[i]->kind != NodeKind::kOutput) continue;
    net.output_slots_.push_back(slot_of[i]);
    net.output_nodes_.push_back(*nodes[i]);
  }
  net.values_.assign(n, 0.0);
  return net;
}

void Network::Activate(std::span<const double> inputs, std::span<double> outputs,
                       double output_slope, double bias) {
  std::copy(inputs.begin(), inputs.end(), values_.begin());
  std::fill_n(values_.begin() + static_cast<std::ptrdiff_t>(num_inputs_), num_bias_, bias);
  for (const Unit& unit : units_) {
    double sum = 0.0;
    for (std::uint32_t i = unit.first_link; i < unit.end_link; ++i) {
      sum += links_[i].weight * values_[links_[i].source];
    }
    const double slope = unit.output ? output_slope : kNeatSigmoidSlope;
    values_[unit.slot] = ribo::Activate(unit.activation, sum, slope);
  }
  for (std::size_t i = 0; i < output_slots_.size(); ++i) outputs[i] = values_[output_slots_[i]];
}

}  // namespace ribo
