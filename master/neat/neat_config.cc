// Validation of NEAT settings.
#include "master/neat/neat_config.h"

#include <cmath>

namespace ribo {
namespace {

bool IsShare(double v) { return v >= 0.0 && v <= 1.0; }  // False for NaN.
bool IsPositive(double v) { return std::isfinite(v) && v > 0.0; }
bool IsNonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

std::optional<std::string> ValidateNeatConfig(const NeatConfig& c) {
  if (c.population_size < 2) return "population_size must be at least 2";
  if (!IsShare(c.elitism)) return "elitism must be in [0, 1]";
  if (!IsShare(c.crossover_share)) return "crossover_share must be in [0, 1]";
  if (!(IsShare(c.survival_share) && c.survival_share > 0.0)) {
    return "survival_share must be in (0, 1]";
  }
  if (!IsShare(c.weight_mutation_probability)) {
    return "weight_mutation_probability must be in [0, 1]";
  }
  if (!IsShare(c.add_link_probability)) return "add_link_probability must be in [0, 1]";
  if (!IsShare(c.add_node_probability)) return "add_node_probability must be in [0, 1]";
  if (!IsShare(c.weight_replacement_probability)) {
    return "weight_replacement_probability must be in [0, 1]";
  }
  if (!IsNonNegative(c.weight_perturbation_sd)) return "weight_perturbation_sd must be >= 0";
  if (!IsPositive(c.weight_limit)) return "weight_limit must be > 0";
  if (!IsNonNegative(c.new_weight_range)) return "new_weight_range must be >= 0";
  if (!IsNonNegative(c.seed_weight_range)) return "seed_weight_range must be >= 0";
  if (!IsShare(c.reenable_probability)) return "reenable_probability must be in [0, 1]";
  if (!IsNonNegative(c.excess_coefficient)) return "excess_coefficient must be >= 0";
  if (!IsNonNegative(c.disjoint_coefficient)) return "disjoint_coefficient must be >= 0";
  if (!IsNonNegative(c.weight_coefficient)) return "weight_coefficient must be >= 0";
  if (!IsNonNegative(c.min_threshold)) return "min_threshold must be >= 0";
  if (!(std::isfinite(c.initial_threshold) && c.initial_threshold >= c.min_threshold)) {
    return "initial_threshold must be finite and >= min_threshold";
  }
  if (!IsNonNegative(c.threshold_step)) return "threshold_step must be >= 0";
  if (c.target_species == 0) return "target_species must be at least 1";
  if (c.stagnation_generations == 0) return "stagnation_generations must be at least 1";
  return std::nullopt;
}

}  // namespace ribo
