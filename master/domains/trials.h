// Trials: many independent NEAT runs on a problem with a known solution, and how fast they
// found it.
#pragma once

#include <cstdint>
#include <vector>

#include "common/util/result.h"
#include "master/domains/problem.h"
#include "master/neat/neat_config.h"

namespace ribo {

struct TrialOutcome {
  bool solved = false;
  std::uint32_t generations = 0;   // Evaluated, the solving one included.
  std::uint64_t evaluations = 0;   // Of all those generations.
  std::uint32_t hidden_nodes = 0;  // Of the first solution in job order, when solved.

  bool operator==(const TrialOutcome&) const = default;
};

struct TrialSummary {
  std::uint32_t runs = 0;
  std::uint32_t solved = 0;
  // Over the solved runs; 0 when none was.
  double mean_evaluations = 0.0;
  double median_evaluations = 0.0;
  double mean_generations = 0.0;
  double median_generations = 0.0;
  double mean_hidden_nodes = 0.0;

  bool operator==(const TrialSummary&) const = default;
};

// One run with seed `seed`, until a generation holds a solution or after `max_generations`.
Result<TrialOutcome> RunTrial(const Problem& problem, const NeatConfig& config, std::uint64_t seed,
                              std::uint32_t max_generations);

// `runs` runs, run r seeded with Rng::DeriveSeed(seed, r).
Result<std::vector<TrialOutcome>> RunTrials(const Problem& problem, const NeatConfig& config,
                                            std::uint32_t runs, std::uint64_t seed,
                                            std::uint32_t max_generations);

TrialSummary Summarize(const std::vector<TrialOutcome>& outcomes);

}  // namespace ribo
