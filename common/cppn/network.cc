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

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// The genome's nodes by id; a node's position in this order indexes every per-node array of
// Compile. Compiling happens once per robot in the master, so it avoids node-based containers.
Result<std::vector<const NodeGene*>> NodesById(const Genome& genome) {
  std::vector<const NodeGene*> nodes(genome.nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) nodes[i] = &genome.nodes[i];
  std::sort(nodes.begin(), nodes.end(),
            [](const NodeGene* a, const NodeGene* b) { return a->id < b->id; });
  for (std::size_t i = 1; i < nodes.size(); ++i) {
    if (nodes[i]->id == nodes[i - 1]->id) {
      return Error{"node gene " + std::to_string(nodes[i]->id) + " appears more than once"};
    }
  }
  return nodes;
}

Status CheckInnovationsUnique(const Genome& genome) {
  std::vector<std::uint64_t> innovations;
  innovations.reserve(genome.connections.size());
  for (const ConnectionGene& gene : genome.connections) innovations.push_back(gene.innovation);
  std::sort(innovations.begin(), innovations.end());
  if (std::adjacent_find(innovations.begin(), innovations.end()) == innovations.end())
    return Status::Ok();
  std::set<std::uint64_t> seen;  // Name the first repeat in genome order.
  for (const ConnectionGene& gene : genome.connections) {
    if (!seen.insert(gene.innovation).second) {
      return Error{DescribeConnection(gene) + ": innovation number appears more than once"};
    }
  }
  return Status::Ok();
}

// An enabled connection between node positions.
struct Edge {
  const ConnectionGene* gene;
  std::uint32_t from;
  std::uint32_t to;
};

// The enabled connections in innovation order, each checked: both ends exist, it ends at a
// computed node, its weight is finite (disabled ones too).
Result<std::vector<Edge>> EnabledEdges(const Genome& genome,
                                       const std::vector<const NodeGene*>& nodes) {
  const auto position = [&](std::uint32_t id) -> std::uint32_t {
    const auto it =
        std::lower_bound(nodes.begin(), nodes.end(), id,
                         [](const NodeGene* node, std::uint32_t v) { return node->id < v; });
    return it != nodes.end() && (*it)->id == id ? static_cast<std::uint32_t>(it - nodes.begin())
                                                : kNone;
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
  return enabled;
}

// Links per node as compressed rows: row i of `list` (from start[i] to start[i + 1]) holds the
// edges whose end_of is node i, in innovation order.
struct Rows {
  std::vector<std::uint32_t> start;
  std::vector<std::uint32_t> list;
};

template <typename EndOf>
Rows RowsBy(const std::vector<Edge>& enabled, std::size_t n, EndOf end_of) {
  Rows rows{std::vector<std::uint32_t>(n + 1, 0), std::vector<std::uint32_t>(enabled.size())};
  for (const Edge& e : enabled) ++rows.start[end_of(e) + 1];
  for (std::size_t i = 0; i < n; ++i) rows.start[i + 1] += rows.start[i];
  std::vector<std::uint32_t> fill(rows.start.begin(), rows.start.end() - 1);
  for (std::uint32_t e = 0; e < enabled.size(); ++e) rows.list[fill[end_of(enabled[e])]++] = e;
  return rows;
}

// The computed nodes (hidden and output) in topological order by Kahn's algorithm, always
// taking the ready node of lowest id; those on a cycle are left out.
std::vector<std::uint32_t> ComputeOrder(const std::vector<const NodeGene*>& nodes,
                                        const std::vector<Edge>& enabled, const Rows& out) {
  const std::size_t n = nodes.size();
  const auto computed = [&](std::uint32_t i) {
    return nodes[i]->kind == NodeKind::kHidden || nodes[i]->kind == NodeKind::kOutput;
  };
  std::vector<int> pending(n, 0);  // Incoming links from computed nodes not yet ordered.
  for (const Edge& e : enabled) {
    if (computed(e.from)) ++pending[e.to];
  }
  std::priority_queue<std::uint32_t, std::vector<std::uint32_t>, std::greater<>> ready;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (computed(i) && pending[i] == 0) ready.push(i);
  }
  std::vector<std::uint32_t> order;
  while (!ready.empty()) {
    const std::uint32_t i = ready.top();
    ready.pop();
    order.push_back(i);
    for (std::uint32_t k = out.start[i]; k < out.start[i + 1]; ++k) {
      const std::uint32_t to = enabled[out.list[k]].to;
      if (--pending[to] == 0) ready.push(to);
    }
  }
  return order;
}

}  // namespace

Result<Network> Network::Compile(const Genome& genome) {
  const Result<std::vector<const NodeGene*>> sorted = NodesById(genome);
  if (!sorted) return sorted.failure();
  const std::vector<const NodeGene*>& nodes = *sorted;
  const std::size_t n = nodes.size();
  if (Status unique = CheckInnovationsUnique(genome); !unique) return unique.failure();
  const Result<std::vector<Edge>> edges = EnabledEdges(genome, nodes);
  if (!edges) return edges.failure();
  const std::vector<Edge>& enabled = *edges;

  // Value slots: the inputs, then the biases, then the computed nodes in order.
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

  const Rows in = RowsBy(enabled, n, [](const Edge& e) { return e.to; });
  const Rows out = RowsBy(enabled, n, [](const Edge& e) { return e.from; });
  for (const std::uint32_t i : ComputeOrder(nodes, enabled, out)) {
    slot_of[i] = slots++;
    Unit unit{slot_of[i], nodes[i]->activation, nodes[i]->kind == NodeKind::kOutput,
              static_cast<std::uint32_t>(net.links_.size()), 0};
    for (std::uint32_t k = in.start[i]; k < in.start[i + 1]; ++k) {
      const Edge& e = enabled[in.list[k]];
      net.links_.push_back(Link{slot_of[e.from], e.gene->weight});
    }
    unit.end_link = static_cast<std::uint32_t>(net.links_.size());
    net.units_.push_back(unit);
  }
  if (slots != n) {
    std::set<std::uint32_t> stuck;
    for (std::size_t i = 0; i < n; ++i) {
      if (slot_of[i] == kNone) stuck.insert(nodes[i]->id);
    }
    std::vector<const ConnectionGene*> genes;
    genes.reserve(enabled.size());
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
