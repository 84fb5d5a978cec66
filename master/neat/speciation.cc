// Compatibility distance, species assignment and offspring allotment.
#include "master/neat/speciation.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace ribo {

Alignment AlignGenes(const Genome& a, const Genome& b) {
  Alignment result;
  const auto& x = a.connections;
  const auto& y = b.connections;
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < x.size() && j < y.size()) {
    if (x[i].innovation == y[j].innovation) {
      ++result.matching;
      result.weight_difference += std::fabs(x[i].weight - y[j].weight);
      ++i;
      ++j;
    } else if (x[i].innovation < y[j].innovation) {
      ++result.disjoint;
      ++i;
    } else {
      ++result.disjoint;
      ++j;
    }
  }
  // Whatever is left of one genome lies beyond the other's largest innovation number.
  result.excess = static_cast<std::uint32_t>((x.size() - i) + (y.size() - j));
  return result;
}

double CompatibilityDistance(const Genome& a, const Genome& b, const NeatConfig& config) {
  const Alignment alignment = AlignGenes(a, b);
  const std::size_t larger = std::max(a.connections.size(), b.connections.size());
  const double n = config.normalize_distance && larger >= config.normalization_min_genes
                       ? static_cast<double>(larger)
                       : 1.0;
  const double mean_weight_difference =
      alignment.matching == 0 ? 0.0 : alignment.weight_difference / alignment.matching;
  return config.excess_coefficient * alignment.excess / n +
         config.disjoint_coefficient * alignment.disjoint / n +
         config.weight_coefficient * mean_weight_difference;
}

void Speciate(std::vector<Individual>& population, std::vector<Species>& species, double threshold,
              const NeatConfig& config, std::uint32_t generation, std::uint32_t& next_species_id) {
  std::vector<std::size_t> members(species.size(), 0);
  for (Individual& individual : population) {
    std::size_t s = 0;
    while (s < species.size() && !(CompatibilityDistance(species[s].representative,
                                                         individual.genome, config) < threshold)) {
      ++s;
    }
    if (s == species.size()) {
      species.push_back({next_species_id++, individual.genome, std::nullopt, generation});
      members.push_back(0);
    }
    individual.species = species[s].id;
    ++members[s];
  }
  std::size_t kept = 0;
  for (std::size_t s = 0; s < species.size(); ++s) {
    if (members[s] == 0) continue;
    if (kept != s) species[kept] = std::move(species[s]);
    ++kept;
  }
  species.resize(kept);
}

double AdjustThreshold(double threshold, std::size_t species_count, const NeatConfig& config) {
  if (species_count > config.target_species) return threshold + config.threshold_step;
  if (species_count < config.target_species) {
    return std::max(config.min_threshold, threshold - config.threshold_step);
  }
  return threshold;
}

std::vector<double> SharedFitness(const std::vector<std::vector<double>>& member_fitness) {
  double lowest = 0.0;
  for (const auto& list : member_fitness) {
    for (double f : list) lowest = std::min(lowest, f);
  }
  std::vector<double> shares;
  shares.reserve(member_fitness.size());
  for (const auto& list : member_fitness) {
    double sum = 0.0;
    for (double f : list) sum += f - lowest;
    shares.push_back(sum / static_cast<double>(list.size()));
  }
  return shares;
}

std::vector<std::uint32_t> AllotOffspring(const std::vector<double>& shares,
                                          const std::vector<bool>& eligible, std::uint32_t total,
                                          std::size_t keep) {
  const std::size_t n = shares.size();
  double sum = 0.0;
  std::size_t eligible_count = 0;
  for (std::size_t s = 0; s < n; ++s) {
    if (!eligible[s]) continue;
    sum += shares[s];
    ++eligible_count;
  }

  // Exact quotas, their whole parts, and the rest by largest remainder.
  std::vector<std::uint32_t> offspring(n, 0);
  std::vector<double> remainder(n, -1.0);  // Ineligible species never get the rest.
  std::uint32_t given = 0;
  for (std::size_t s = 0; s < n; ++s) {
    if (!eligible[s]) continue;
    const double part = sum > 0.0 ? shares[s] / sum : 1.0 / static_cast<double>(eligible_count);
    const double quota = part * total;
    offspring[s] = static_cast<std::uint32_t>(std::floor(quota));
    remainder[s] = quota - offspring[s];
    given += offspring[s];
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return remainder[a] > remainder[b]; });
  // The whole parts never exceed the total; hand out what is left one by one (round after
  // round, should rounding have left more than one per eligible species).
  for (std::size_t k = 0; given < total; k = (k + 1) % n) {
    if (!eligible[order[k]]) continue;
    ++offspring[order[k]];
    ++given;
  }

  if (offspring[keep] == 0) {
    --*std::max_element(offspring.begin(), offspring.end());
    offspring[keep] = 1;
  }
  return offspring;
}

}  // namespace ribo
