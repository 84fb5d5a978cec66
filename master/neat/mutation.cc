// NEAT's mutation operators over feed-forward genomes.
#include "master/neat/mutation.h"

#include <algorithm>
#include <map>
#include <set>
#include <utility>
#include <vector>

namespace ribo {
namespace {

using Adjacency = std::map<std::uint32_t, std::vector<std::uint32_t>>;

Adjacency Successors(const Genome& genome) {
  Adjacency out;
  for (const ConnectionGene& gene : genome.connections) out[gene.from].push_back(gene.to);
  return out;
}

// Every node reachable from `start` (itself included) along connections.
std::set<std::uint32_t> Descendants(const Adjacency& out, std::uint32_t start) {
  std::set<std::uint32_t> seen = {start};
  std::vector<std::uint32_t> stack = {start};
  while (!stack.empty()) {
    const std::uint32_t node = stack.back();
    stack.pop_back();
    const auto next = out.find(node);
    if (next == out.end()) continue;
    for (std::uint32_t to : next->second) {
      if (seen.insert(to).second) stack.push_back(to);
    }
  }
  return seen;
}

void InsertConnection(Genome& genome, const ConnectionGene& gene) {
  const auto at = std::lower_bound(
      genome.connections.begin(), genome.connections.end(), gene.innovation,
      [](const ConnectionGene& g, std::uint64_t innovation) { return g.innovation < innovation; });
  genome.connections.insert(at, gene);
}

void InsertNode(Genome& genome, const NodeGene& node) {
  const auto at = std::lower_bound(genome.nodes.begin(), genome.nodes.end(), node.id,
                                   [](const NodeGene& n, std::uint32_t id) { return n.id < id; });
  genome.nodes.insert(at, node);
}

}  // namespace

bool WouldCreateCycle(const Genome& genome, std::uint32_t from, std::uint32_t to) {
  return Descendants(Successors(genome), to).contains(from);
}

void MutateWeights(Genome& genome, const NeatConfig& config, Rng& rng) {
  for (ConnectionGene& gene : genome.connections) {
    if (rng.Chance(config.weight_replacement_probability)) {
      gene.weight = rng.Uniform(-config.new_weight_range, config.new_weight_range);
    } else {
      gene.weight += rng.Normal() * config.weight_perturbation_sd;
    }
    gene.weight = std::clamp(gene.weight, -config.weight_limit, config.weight_limit);
  }
}

bool AddLink(Genome& genome, InnovationRecords& records, const NeatConfig& config, Rng& rng) {
  // Candidate pairs, in (target, source) id order so that the draw is deterministic.
  const Adjacency out = Successors(genome);
  std::set<std::pair<std::uint32_t, std::uint32_t>> linked;
  for (const ConnectionGene& gene : genome.connections) linked.emplace(gene.from, gene.to);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> candidates;
  for (const NodeGene& target : genome.nodes) {
    if (target.kind != NodeKind::kHidden && target.kind != NodeKind::kOutput) continue;
    const std::set<std::uint32_t> below = Descendants(out, target.id);
    for (const NodeGene& source : genome.nodes) {
      if (source.kind == NodeKind::kOutput || below.contains(source.id)) continue;
      if (!linked.contains({source.id, target.id})) candidates.emplace_back(source.id, target.id);
    }
  }
  if (candidates.empty()) return false;

  const auto [from, to] = candidates[rng.Below(candidates.size())];
  const double weight = rng.Uniform(-config.new_weight_range, config.new_weight_range);
  InsertConnection(genome, {records.Link(from, to), from, to, weight, true});
  return true;
}

bool AddNode(Genome& genome, InnovationRecords& records, Rng& rng) {
  std::vector<std::size_t> enabled;
  for (std::size_t i = 0; i < genome.connections.size(); ++i) {
    if (genome.connections[i].enabled) enabled.push_back(i);
  }
  if (enabled.empty()) return false;

  const ConnectionGene old = genome.connections[enabled[rng.Below(enabled.size())]];
  const Activation activation = kHiddenActivations[rng.Below(kHiddenActivations.size())];
  const SplitNumbers numbers = records.Split(old.innovation, old.from, old.to);
  const bool taken = std::any_of(genome.nodes.begin(), genome.nodes.end(),
                                 [&](const NodeGene& n) { return n.id == numbers.node; });
  if (taken) return false;

  for (ConnectionGene& gene : genome.connections) {
    if (gene.innovation == old.innovation) gene.enabled = false;
  }
  InsertNode(genome, {numbers.node, NodeKind::kHidden, activation});
  InsertConnection(genome, {numbers.in_innovation, old.from, numbers.node, 1.0, true});
  InsertConnection(genome, {numbers.out_innovation, numbers.node, old.to, old.weight, true});
  return true;
}

void MutateAsexual(Genome& genome, InnovationRecords& records, const NeatConfig& config, Rng& rng) {
  if (rng.Chance(config.weight_mutation_probability)) MutateWeights(genome, config, rng);
  if (rng.Chance(config.add_node_probability)) AddNode(genome, records, rng);
  if (rng.Chance(config.add_link_probability)) AddLink(genome, records, config, rng);
}

}  // namespace ribo
