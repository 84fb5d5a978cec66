// Speciation: compatibility distance, assignment of genomes to species, the threshold's
// adjustment, and the allotment of offspring to species by shared fitness.
#pragma once

#include <cstdint>
#include <vector>

#include "common/cppn/genome.h"
#include "master/neat/neat_config.h"
#include "master/neat/run_state.h"

namespace ribo {

// How two genomes' connection genes line up by innovation number.
struct Alignment {
  std::uint32_t matching = 0;
  std::uint32_t disjoint = 0;      // Unmatched, within the other genome's innovation range.
  std::uint32_t excess = 0;        // Unmatched, beyond the other genome's largest innovation.
  double weight_difference = 0.0;  // Sum of |weight difference| over matching genes.

  bool operator==(const Alignment&) const = default;
};

// REQUIRES: both genomes' connections sorted by innovation number.
Alignment AlignGenes(const Genome& a, const Genome& b);

// excess * E / n + disjoint * D / n + weight * (mean weight difference of matching genes),
// n as NeatConfig says. REQUIRES: as AlignGenes.
double CompatibilityDistance(const Genome& a, const Genome& b, const NeatConfig& config);

// Sets each individual's species: the first species (in list order) whose representative is
// closer than `threshold`; an individual close to none founds a new species (id
// next_species_id++, itself the representative, founded at `generation`) that later ones may
// join. Species left without members are removed.
void Speciate(std::vector<Individual>& population, std::vector<Species>& species, double threshold,
              const NeatConfig& config, std::uint32_t generation, std::uint32_t& next_species_id);

// The threshold moved one step towards target_species: up when there are more species, down
// when fewer, never below min_threshold.
double AdjustThreshold(double threshold, std::size_t species_count, const NeatConfig& config);

// Explicit fitness sharing: each species' share of the offspring, the sum over its members of
// (fitness - lowest) divided by the species size, where lowest = min(0, the smallest fitness of
// all) so that no share is negative. member_fitness[s] lists species s's fitness values.
// REQUIRES: every list non-empty.
std::vector<double> SharedFitness(const std::vector<std::vector<double>>& member_fitness);

// Offspring per species, summing exactly to `total`: in proportion to `shares` (each species'
// adjusted fitness sum) among the species with `eligible` set, by largest remainder (ties to the
// lower index); equal shares when every eligible share is 0. Species `keep` gets at least one,
// taken if need be from the species with most (ties to the lower index).
// REQUIRES: shares.size() == eligible.size(), shares >= 0, eligible[keep], total >= 1.
std::vector<std::uint32_t> AllotOffspring(const std::vector<double>& shares,
                                          const std::vector<bool>& eligible, std::uint32_t total,
                                          std::size_t keep);

}  // namespace ribo
