// Validation of NEAT settings.
#include "master/neat/neat_config.h"

#include <cmath>
#include <string>
#include <utility>

namespace ribo {
namespace {

bool IsShare(double v) { return v >= 0.0 && v <= 1.0; }  // False for NaN.
bool IsPositive(double v) { return std::isfinite(v) && v > 0.0; }
bool IsNonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

Status ValidateNeatConfig(const NeatConfig& c) {
  if (c.population_size < 2) return Error{"population_size must be at least 2"};
  if (!IsShare(c.elitism)) return Error{"elitism must be in [0, 1]"};
  if (!IsShare(c.crossover_share)) return Error{"crossover_share must be in [0, 1]"};
  if (!(IsShare(c.survival_share) && c.survival_share > 0.0)) {
    return Error{"survival_share must be in (0, 1]"};
  }
  if (!IsShare(c.weight_mutation_probability)) {
    return Error{"weight_mutation_probability must be in [0, 1]"};
  }
  if (!IsShare(c.add_link_probability)) return Error{"add_link_probability must be in [0, 1]"};
  if (!IsShare(c.add_node_probability)) return Error{"add_node_probability must be in [0, 1]"};
  if (!IsShare(c.weight_replacement_probability)) {
    return Error{"weight_replacement_probability must be in [0, 1]"};
  }
  if (!IsNonNegative(c.weight_perturbation_sd)) return Error{"weight_perturbation_sd must be >= 0"};
  if (!IsPositive(c.weight_limit)) return Error{"weight_limit must be > 0"};
  if (!IsNonNegative(c.new_weight_range)) return Error{"new_weight_range must be >= 0"};
  if (!IsNonNegative(c.seed_weight_range)) return Error{"seed_weight_range must be >= 0"};
  if (c.initial_mutations > kMaxInitialMutations)
    return Error{"initial_mutations must be at most " + std::to_string(kMaxInitialMutations)};
  if (!IsShare(c.reenable_probability)) return Error{"reenable_probability must be in [0, 1]"};
  if (!IsNonNegative(c.excess_coefficient)) return Error{"excess_coefficient must be >= 0"};
  if (!IsNonNegative(c.disjoint_coefficient)) return Error{"disjoint_coefficient must be >= 0"};
  if (!IsNonNegative(c.weight_coefficient)) return Error{"weight_coefficient must be >= 0"};
  if (!IsNonNegative(c.min_threshold)) return Error{"min_threshold must be >= 0"};
  if (!(std::isfinite(c.initial_threshold) && c.initial_threshold >= c.min_threshold)) {
    return Error{"initial_threshold must be finite and >= min_threshold"};
  }
  if (!IsNonNegative(c.threshold_step)) return Error{"threshold_step must be >= 0"};
  if (c.target_species == 0) return Error{"target_species must be at least 1"};
  if (c.stagnation_generations == 0) return Error{"stagnation_generations must be at least 1"};
  const NoveltyConfig& n = c.novelty;
  if (n.neighbours == 0 || n.neighbours > kMaxNoveltyNeighbours) {
    return Error{"novelty.neighbours must be in [1, " + std::to_string(kMaxNoveltyNeighbours) +
                 "]"};
  }
  if (!IsPositive(n.initial_threshold_m)) return Error{"novelty.initial_threshold_m must be > 0"};
  if (!(std::isfinite(n.threshold_raise) && n.threshold_raise >= 1.0)) {
    return Error{"novelty.threshold_raise must be finite and >= 1"};
  }
  if (!(IsPositive(n.threshold_fall) && n.threshold_fall <= 1.0)) {
    return Error{"novelty.threshold_fall must be in (0, 1]"};
  }
  if (!IsShare(n.fitness_weight)) return Error{"novelty.fitness_weight must be in [0, 1]"};
  const MapElitesConfig& g = c.map_elites;
  for (const auto& [bins, name] :
       {std::pair{g.height_bins, "height_bins"}, std::pair{g.fold_bins, "fold_bins"}}) {
    if (bins == 0 || bins > kMaxGridBins) {
      return Error{std::string("map_elites.") + name + " must be in [1, " +
                   std::to_string(kMaxGridBins) + "]"};
    }
  }
  if (!IsPositive(g.max_height_ratio)) return Error{"map_elites.max_height_ratio must be > 0"};
  return Status::Ok();
}

}  // namespace ribo
