// Repeated runs to a solution, and their statistics.
#include "master/domains/trials.h"

#include <algorithm>
#include <optional>

#include "common/util/rng.h"
#include "common/util/sample_statistics.h"
#include "master/neat/in_process.h"
#include "master/neat/neat.h"

namespace ribo {
namespace {

std::uint32_t CountHidden(const Genome& genome) {
  return static_cast<std::uint32_t>(
      std::count_if(genome.nodes.begin(), genome.nodes.end(),
                    [](const NodeGene& n) { return n.kind == NodeKind::kHidden; }));
}

}  // namespace

Result<TrialOutcome> RunTrial(const Problem& problem, const NeatConfig& config, std::uint64_t seed,
                              std::uint32_t max_generations) {
  Result<Neat> run = Neat::Start(config, problem.seed, seed);
  if (!run) return run.failure();
  TrialOutcome outcome;
  while (outcome.generations < max_generations) {
    std::optional<Genome> solution;
    const auto fitness = [&](const Genome& genome) -> Result<double> {
      const Result<Score> score = problem.score(genome);
      if (!score) return score.failure();
      if (score->solved && !solution) solution = genome;
      return score->fitness;
    };
    const Result<GenerationStats> stats = EvaluateGeneration(run.value(), fitness);
    if (!stats) return stats.failure();
    outcome.generations = stats->generation + 1;
    outcome.evaluations = stats->evaluations;
    if (solution) {
      outcome.solved = true;
      outcome.hidden_nodes = CountHidden(*solution);
      break;
    }
  }
  return outcome;
}

Result<std::vector<TrialOutcome>> RunTrials(const Problem& problem, const NeatConfig& config,
                                            std::uint32_t runs, std::uint64_t seed,
                                            std::uint32_t max_generations) {
  std::vector<TrialOutcome> outcomes;
  for (std::uint32_t r = 0; r < runs; ++r) {
    Result<TrialOutcome> outcome =
        RunTrial(problem, config, Rng::DeriveSeed(seed, r), max_generations);
    if (!outcome) return outcome.failure().Within("run " + std::to_string(r) + ": ");
    outcomes.push_back(*outcome);
  }
  return outcomes;
}

TrialSummary Summarize(const std::vector<TrialOutcome>& outcomes) {
  TrialSummary summary;
  summary.runs = static_cast<std::uint32_t>(outcomes.size());
  std::vector<double> evaluations;
  std::vector<double> generations;
  std::vector<double> hidden;
  for (const TrialOutcome& outcome : outcomes) {
    if (!outcome.solved) continue;
    ++summary.solved;
    evaluations.push_back(static_cast<double>(outcome.evaluations));
    generations.push_back(outcome.generations);
    hidden.push_back(outcome.hidden_nodes);
  }
  if (summary.solved == 0) return summary;  // The figures of solutions stay 0.
  summary.mean_evaluations = Mean(evaluations);
  summary.median_evaluations = Median(evaluations);
  summary.mean_generations = Mean(generations);
  summary.median_generations = Median(generations);
  summary.mean_hidden_nodes = Mean(hidden);
  return summary;
}

}  // namespace ribo
