// Neat: one CPPN-NEAT run as a state machine over an evaluation seam. The run hands out the
// jobs of the current generation, takes their fitness back in any order and at any time, and
// breeds the next generation only once every result is in. It does no I/O and reads no clock;
// its only randomness is its own Rng, seeded once, so a seed determines the run bit for bit.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "common/cppn/genome.h"
#include "common/util/result.h"
#include "master/neat/neat_config.h"
#include "master/neat/run_state.h"

namespace ribo {

// Names one evaluation: an individual of a generation.
struct JobKey {
  std::uint32_t generation = 0;
  std::uint32_t individual = 0;  // Index in the population.

  bool operator==(const JobKey&) const = default;
};

// A job names its individual's genome in the population, which stays put until Advance or a
// Restore: jobs are handed out and serialised at once, so copying every genome would be waste.
struct Job {
  JobKey key;
  const Genome* genome = nullptr;
};

enum class ReportOutcome : std::uint8_t {
  kRecorded,         // The first result for this job.
  kAlreadyRecorded,  // The same result again; nothing changes.
  kStale,            // A result for an earlier generation; ignored.
};

class Neat {
 public:
  // A new run: the seed genome with its weights drawn anew and one asexual mutation, once per
  // member of the first generation, then speciated. Fails on an invalid config, or a seed that
  // does not compile (Network::Compile), has no output, or lists connection genes out of
  // innovation order or node genes out of id order.
  static Result<Neat> Start(const NeatConfig& config, const Genome& seed, std::uint64_t seed_value);

  // A run continued from a saved state. Fails when the state does not fit the config (its
  // population size), or is inconsistent (an individual of an unknown species, an id or
  // innovation number not below its counter).
  static Result<Neat> Restore(const NeatConfig& config, RunState state);

  const NeatConfig& config() const { return config_; }
  const RunState& state() const { return state_; }
  std::uint32_t generation() const { return state_.generation; }

  // The jobs of the current generation whose results are not in yet, in individual order. Their
  // genome pointers hold until the next Advance.
  std::vector<Job> PendingJobs() const;

  // Records the assessment of a job of the current generation. Fails on a job of a later
  // generation or an unknown individual, a value that is not finite, a fitness other than the
  // one already recorded for the job, or (under novelty search) a behaviour that is empty or of
  // another length than the others'.
  Result<ReportOutcome> Report(const JobKey& key, const Assessment& assessment);
  // The same for a fitness alone: it is the objective, with no behaviour.
  Result<ReportOutcome> Report(const JobKey& key, double fitness);

  // Forgets the fitness recorded for a job of the current generation, so that the job is
  // pending again (its evaluator turned out untrustworthy). Fails on another generation or an
  // unknown individual.
  Status Retract(const JobKey& key);

  // True when every job of the current generation has its result.
  bool Complete() const;

  // Closes the current generation: records its statistics, then breeds and speciates the next
  // generation, which becomes current: by NEAT from each member's selection score (its
  // objective, or its novelty), or under MAP-Elites from the grid the generation joined. Fails,
  // changing nothing, unless Complete().
  Result<GenerationStats> Advance();

 private:
  Neat(const NeatConfig& config, RunState state) : config_(config), state_(std::move(state)) {}

  // What NEAT's selection maximises for each member: its objective, or under novelty search its
  // novelty score, updating the archive and recording it in `stats`.
  std::vector<double> SelectionScores(GenerationStats& stats);
  // Breeds the next population from the evaluated current one by `score`, counting in `bred`
  // how.
  std::vector<Individual> Reproduce(const std::vector<double>& score, GenerationStats& bred);
  // Records each species' progress by its members' scores (`members` best first), and allots
  // the offspring by shared score among those not stagnant (the champion's always).
  std::vector<std::uint32_t> AllotBySpecies(const std::vector<std::vector<std::size_t>>& members,
                                            const std::vector<double>& score,
                                            std::size_t champion_species);
  // Appends a species' `count` offspring to `next`: its elites, then crossovers and mutated
  // copies of parents drawn by `raised` score from its best members (`list`, best first).
  void BreedSpecies(const std::vector<std::size_t>& list, std::uint32_t count, bool holds_champion,
                    const std::vector<double>& score, const std::vector<double>& raised,
                    std::vector<Individual>& next, GenerationStats& bred);
  // MAP-Elites: places the generation in the grid, then breeds each member of the next one by
  // mutating an elite drawn uniformly.
  std::vector<Individual> BreedFromGrid(GenerationStats& bred);

  NeatConfig config_;
  RunState state_;
};

}  // namespace ribo
