// Novelty search's arithmetic (Lehman and Stanley 2011; docs/model.md "Search beyond the
// paper"): how novel each behaviour is, which join the archive, and the scores selection uses.
// Pure; every sum runs in a fixed order, so the same inputs give the same bits.
#pragma once

#include <cstdint>
#include <vector>

#include "master/neat/neat_config.h"

namespace ribo {

using Behaviour = std::vector<double>;

// Each member's novelty: the mean Euclidean distance from its behaviour to the `neighbours`
// nearest of the other members and the archive (all of them when there are fewer; 0 when there
// are none). REQUIRES: every behaviour of the same length.
std::vector<double> Novelty(const std::vector<Behaviour>& population,
                            const std::vector<Behaviour>& archive, std::uint32_t neighbours);

// Adds to `archive`, in population order, every member whose novelty exceeds `threshold`, and
// returns the threshold for the next generation: raised when more than max_additions joined,
// lowered when none did (NoveltyConfig). `added` receives how many joined.
double GrowArchive(const std::vector<Behaviour>& population, const std::vector<double>& novelty,
                   double threshold, const NoveltyConfig& config, std::vector<Behaviour>& archive,
                   std::uint32_t& added);

// Each value's rank among `values` scaled to [0, 1] (0 the lowest, 1 the highest, ties sharing
// their mean rank); all 0.5 for a single value.
std::vector<double> ScaledRanks(const std::vector<double>& values);

// What selection maximises under novelty search: the novelty itself when fitness_weight is 0,
// else (1 - w) * its scaled rank + w * the objective's scaled rank.
std::vector<double> NoveltyScores(const std::vector<double>& novelty,
                                  const std::vector<double>& objective, double fitness_weight);

}  // namespace ribo
