// RunState: all mutable state of a NEAT run (population, species, innovation records, id
// counters, random generator, history). With the NeatConfig it determines the rest of the run.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "common/cppn/genome.h"
#include "common/util/rng.h"
#include "master/neat/innovation.h"

namespace ribo {

// What an evaluation tells the run of an individual (NeatConfig::search).
struct Assessment {
  double fitness = 0.0;           // The score the run reports: best, mean, the run's best robot.
  double objective = 0.0;         // What objective selection maximises: the fitness, or lower.
  std::vector<double> behaviour;  // Novelty's descriptor: the same length for every member.
  std::array<double, 2> niche{};  // MAP-Elites' two descriptors.
  bool barred_from_grid = false;  // MAP-Elites may not file it (map_elites.admit_rejected off).

  bool operator==(const Assessment&) const = default;
};

struct Individual {
  Genome genome;
  std::uint32_t species = 0;        // Species id.
  std::optional<double> fitness{};  // Absent until its evaluation is reported.
  // The rest of its Assessment, meaningful once the fitness is in.
  double objective = 0.0;
  std::vector<double> behaviour{};
  std::array<double, 2> niche{};
  bool barred_from_grid = false;

  bool operator==(const Individual&) const = default;
};

// A MAP-Elites grid's occupant: the design of best objective found in its cell.
struct Elite {
  std::uint32_t cell = 0;
  Genome genome{};
  double fitness = 0.0;
  double objective = 0.0;
  std::array<double, 2> niche{};

  bool operator==(const Elite&) const = default;
};

struct Species {
  std::uint32_t id = 0;
  Genome representative;  // New genomes closer to it than the threshold join the species.
  std::optional<double> best_fitness;             // Best of its members so far.
  std::uint32_t last_improvement_generation = 0;  // When best_fitness last rose (or founded).

  bool operator==(const Species&) const = default;
};

// What one generation came to, once every member was evaluated.
struct GenerationStats {
  std::uint32_t generation = 0;
  double best_fitness = 0.0;
  double mean_fitness = 0.0;
  std::uint32_t species = 0;
  double threshold = 0.0;  // The compatibility threshold the generation was split by.
  std::uint64_t champion_id = 0;
  std::uint32_t champion_hidden_nodes = 0;
  std::uint32_t champion_enabled_connections = 0;
  std::uint64_t evaluations = 0;  // Since the start of the run, this generation included.
  // How the next generation was bred from this one.
  std::uint32_t elites = 0;               // Copied unchanged.
  std::uint32_t crossover_offspring = 0;  // Crossover without mutation.
  std::uint32_t mutation_offspring = 0;   // A copy of one parent, mutated.
  // Search beyond the paper, after this generation: the archive's size (novelty: behaviours;
  // MAP-Elites: occupied cells), novelty's threshold, the grid's coverage and QD-score.
  std::uint32_t archive_size = 0;
  double novelty_threshold = 0.0;
  double coverage = 0.0;
  double qd_score = 0.0;

  bool operator==(const GenerationStats&) const = default;
};

struct RunState {
  std::uint32_t generation = 0;
  std::vector<Individual> population;  // The job key of an individual is its index here.
  std::vector<Species> species;        // In id order.
  double threshold = 0.0;              // Compatibility threshold for the next speciation.
  InnovationRecords innovations;       // With the node id and innovation counters.
  std::uint64_t next_genome_id = 0;
  std::uint32_t next_species_id = 0;
  Rng rng;
  std::uint64_t evaluations = 0;      // Reported evaluations of completed generations.
  std::optional<Genome> best_genome;  // The fittest genome of the run so far.
  double best_fitness = 0.0;          // Its fitness; meaningful when best_genome is set.
  std::vector<GenerationStats> history;
  // Novelty search: the archive of behaviours and the novelty it takes to join it.
  std::vector<std::vector<double>> novelty_archive;
  double novelty_threshold = 0.0;
  std::vector<Elite> elites;  // MAP-Elites: the grid's occupants in cell order.

  bool operator==(const RunState&) const = default;
};

}  // namespace ribo
