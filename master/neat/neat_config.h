// NeatConfig: every parameter of CPPN-NEAT (docs/model.md "Evolution: CPPN-NEAT"). Defaults are
// the paper's (section 4.2) or pinned there, and match NeatConfig in proto/ribo/v1/neat.proto.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "common/util/result.h"

namespace ribo {

// An input-sanity limit (a sweep file may ask for anything): far above any experiment.
inline constexpr std::uint32_t kMaxInitialMutations = 1000;

// What selection maximises (docs/model.md "Search beyond the paper").
enum class SearchMode : std::uint8_t {
  kObjective,  // The paper: by fitness.
  kNovelty,    // By novelty of behaviour (Lehman and Stanley 2011).
  kMapElites,  // Offspring of a grid of elites (Mouret and Clune 2015).
};

// Novelty: the mean distance of a behaviour to its `neighbours` nearest among the population and
// the archive. Members more novel than the threshold join the archive; the threshold is
// multiplied by threshold_raise when more than max_additions joined in a generation, by
// threshold_fall when none did.
struct NoveltyConfig {
  std::uint32_t neighbours = 15;
  double initial_threshold_m = 1.0;
  std::uint32_t max_additions = 4;
  double threshold_raise = 1.2;
  double threshold_fall = 0.95;
  // 0: novelty alone; above 0: (1 - w) * novelty rank + w * objective rank, ranks in [0, 1].
  double fitness_weight = 0.0;

  bool operator==(const NoveltyConfig&) const = default;
};

// MAP-Elites' grid: niche[0] (height over length) in height_bins up to max_height_ratio, niche[1]
// (the share of segments that fold) in fold_bins over [0, 1]; values beyond the top in the last.
struct MapElitesConfig {
  std::uint32_t height_bins = 10;
  double max_height_ratio = 1.0;
  std::uint32_t fold_bins = 10;
  // False: only designs that walked hold cells; until one does, the parents are the generation
  // just evaluated (docs/model.md "Search beyond the paper").
  bool admit_rejected = true;

  std::uint32_t cells() const { return height_bins * fold_bins; }
  bool operator==(const MapElitesConfig&) const = default;
};

// Sanity limits on what a sweep file may ask of the search modes.
inline constexpr std::uint32_t kMaxNoveltyNeighbours = 1000;
inline constexpr std::uint32_t kMaxGridBins = 1000;

struct NeatConfig {
  std::uint32_t population_size = 100;

  // Reproduction. Each species keeps round(elitism * its offspring) of its best members
  // unchanged (the champion's species at least one); of its other offspring a share
  // `crossover_share` comes from crossover without mutation, the rest from mutation only.
  double elitism = 0.1;
  double crossover_share = 0.5;
  // The best share of a species that may breed: at least two members when the species has two,
  // and every member tied with the last one in (so a species whose fitness is all equal breeds
  // from all of it). A species of one takes its crossover mate from the rest of the population.
  double survival_share = 0.2;

  // Asexual offspring: each mutation is drawn independently with its probability.
  double weight_mutation_probability = 0.75;
  double add_link_probability = 0.1;
  double add_node_probability = 0.05;

  // A weight mutation visits every connection gene: it draws a new weight with probability
  // weight_replacement_probability, else adds a normal deviate of sd weight_perturbation_sd.
  double weight_replacement_probability = 0.1;
  double weight_perturbation_sd = 0.5;
  double weight_limit = 8.0;            // Weights are clamped to +-this.
  double new_weight_range = 1.0;        // Replacements and new links: uniform in +-this.
  double seed_weight_range = 1.0;       // The first generation's weights: uniform in +-this.
  std::uint32_t initial_mutations = 1;  // Asexual mutations of each first-generation member.

  // Crossover: a gene disabled in either parent is enabled in the child with this probability.
  double reenable_probability = 0.25;

  // Compatibility distance: excess * E / n + disjoint * D / n + weight * W, with W the mean
  // absolute weight difference of matching genes. n is 1 (Stanley's NEAT code) unless
  // normalize_distance: then n is the larger connection gene count once either genome has
  // normalization_min_genes genes (the NEAT paper's rule). Normalised distances shrink as
  // genomes grow, below what threshold_step and min_threshold can follow: the species merge
  // into one.
  double excess_coefficient = 1.0;
  double disjoint_coefficient = 1.0;
  double weight_coefficient = 0.1;
  bool normalize_distance = false;
  std::uint32_t normalization_min_genes = 20;

  // The compatibility threshold starts at initial_threshold and moves by threshold_step each
  // generation towards target_species species, never below min_threshold.
  double initial_threshold = 3.0;
  double threshold_step = 0.3;
  double min_threshold = 0.3;
  std::uint32_t target_species = 10;

  // A species whose best fitness has not improved for this many generations gets no
  // offspring, unless it holds the generation's champion.
  std::uint32_t stagnation_generations = 15;

  // Search beyond the paper; the reported fitness is the walk's score under every mode.
  SearchMode search = SearchMode::kObjective;
  NoveltyConfig novelty;
  MapElitesConfig map_elites;
  // A rejected design's selection score is minus the share of its part pairs that overlap.
  bool graded_rejection = false;

  bool operator==(const NeatConfig&) const = default;
};

// Returns what is wrong, naming the field, or nothing when every value is usable.
Status ValidateNeatConfig(const NeatConfig& config);

}  // namespace ribo
