// The mutations of NEAT: weight perturbation and replacement, add link, add node.
//
// Genomes handled here keep two invariants, which every operator preserves: connection genes
// sorted by innovation number and node genes sorted by id; and all connections, enabled or
// not, forming an acyclic graph (crossover may re-enable a disabled gene, so those count too).
#pragma once

#include <cstdint>

#include "common/cppn/genome.h"
#include "common/util/rng.h"
#include "master/neat/innovation.h"
#include "master/neat/neat_config.h"

namespace ribo {

// True when a link from -> to would close a cycle among the genome's connections (enabled or
// disabled), that is when from == to or `to` already leads to `from`.
bool WouldCreateCycle(const Genome& genome, std::uint32_t from, std::uint32_t to);

// Visits every connection gene: with probability weight_replacement_probability its weight is
// drawn anew, uniform in +-new_weight_range; otherwise a normal deviate of standard deviation
// weight_perturbation_sd is added. Weights are then clamped to +-weight_limit.
void MutateWeights(Genome& genome, const NeatConfig& config, Rng& rng);

// Adds a link with a weight uniform in +-new_weight_range, drawn uniformly among the pairs of
// nodes not yet linked (source: input, bias or hidden; target: hidden or output) that keep the
// network acyclic. Returns false, leaving the genome unchanged, when there is no such pair.
bool AddLink(Genome& genome, InnovationRecords& records, const NeatConfig& config, Rng& rng);

// Splits an enabled connection drawn uniformly: it is disabled, and a new hidden node with an
// activation drawn uniformly from kHiddenActivations takes its place, linked in with weight 1
// and out with the old weight. Returns false, leaving the genome unchanged, when there is no
// enabled connection, or when the genome already holds the node this split is numbered with.
bool AddNode(Genome& genome, InnovationRecords& records, Rng& rng);

// The mutation of an asexual offspring: weight mutation, add node and add link, each drawn
// independently with its probability, applied in that order.
void MutateAsexual(Genome& genome, InnovationRecords& records, const NeatConfig& config, Rng& rng);

}  // namespace ribo
