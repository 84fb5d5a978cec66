// The NEAT generation cycle: evaluation bookkeeping, statistics, reproduction, speciation.
#include "master/neat/neat.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "common/cppn/network.h"
#include "master/neat/crossover.h"
#include "master/neat/map_elites.h"
#include "master/neat/mutation.h"
#include "master/neat/novelty.h"
#include "master/neat/speciation.h"

namespace ribo {
namespace {

std::string Describe(const JobKey& key) {
  return "job (generation " + std::to_string(key.generation) + ", individual " +
         std::to_string(key.individual) + ")";
}

// Checks the invariants the operators rely on: genes in order, and a network that compiles
// and stays acyclic with every connection enabled (as crossover may enable them).
Status CheckGenome(const Genome& genome) {
  const bool nodes_sorted =
      std::is_sorted(genome.nodes.begin(), genome.nodes.end(),
                     [](const NodeGene& a, const NodeGene& b) { return a.id < b.id; });
  if (!nodes_sorted) return Error{"node genes are not in id order"};
  const bool connections_sorted = std::is_sorted(
      genome.connections.begin(), genome.connections.end(),
      [](const ConnectionGene& a, const ConnectionGene& b) { return a.innovation < b.innovation; });
  if (!connections_sorted) return Error{"connection genes are not in innovation order"};
  Genome all_enabled = genome;
  for (ConnectionGene& gene : all_enabled.connections) gene.enabled = true;
  const Result<Network> network = Network::Compile(all_enabled);
  if (!network) return network.failure();
  if (network->num_outputs() == 0) return Error{"the genome has no output node"};
  return Status::Ok();
}

bool AllFinite(const std::vector<double>& values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

// The first of the highest scores.
std::size_t Best(const std::vector<double>& score) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < score.size(); ++i) {
    if (score[i] > score[best]) best = i;
  }
  return best;
}

std::uint32_t CountHidden(const Genome& genome) {
  return static_cast<std::uint32_t>(
      std::count_if(genome.nodes.begin(), genome.nodes.end(),
                    [](const NodeGene& n) { return n.kind == NodeKind::kHidden; }));
}

std::uint32_t CountEnabled(const Genome& genome) {
  return static_cast<std::uint32_t>(
      std::count_if(genome.connections.begin(), genome.connections.end(),
                    [](const ConnectionGene& c) { return c.enabled; }));
}

// Roulette-wheel choice of a position in `weight` by its weight, never `excluded` (which may be
// weight.size(), excluding none); uniform when the weights of the others sum to 0.
// REQUIRES: a position other than `excluded`.
std::size_t Select(const std::vector<double>& weight, std::size_t excluded, Rng& rng) {
  const std::size_t n = weight.size();
  double total = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i != excluded) total += weight[i];
  }
  if (total > 0.0) {
    double r = rng.Uniform() * total;
    std::size_t last = n;
    for (std::size_t i = 0; i < n; ++i) {
      if (i == excluded || weight[i] <= 0.0) continue;
      last = i;
      r -= weight[i];
      if (r < 0.0) return i;
    }
    return last;  // Rounding left r a hair above 0.
  }
  const std::size_t count = excluded < n ? n - 1 : n;
  const std::size_t pick = rng.Below(count);
  return excluded < n && pick >= excluded ? pick + 1 : pick;
}

// The members of each species, in the order of `species`: best score first, ties by index.
std::vector<std::vector<std::size_t>> MembersBySpecies(const std::vector<Individual>& population,
                                                       const std::vector<Species>& species,
                                                       const std::vector<double>& score) {
  std::map<std::uint32_t, std::size_t> position;  // Species id -> index in `species`.
  for (std::size_t s = 0; s < species.size(); ++s) position[species[s].id] = s;
  std::vector<std::vector<std::size_t>> members(species.size());
  for (std::size_t i = 0; i < population.size(); ++i) {
    members[position.at(population[i].species)].push_back(i);
  }
  for (auto& list : members) {
    std::stable_sort(list.begin(), list.end(),
                     [&](std::size_t a, std::size_t b) { return score[a] > score[b]; });
  }
  return members;
}

// How many of a species' best members may be parents: the best share, at least two (so that
// crossover stays within the species), and every member tied with the last of them.
std::size_t ParentPoolSize(const std::vector<std::size_t>& list, const std::vector<double>& score,
                           double survival_share) {
  std::size_t pool_size = std::clamp<std::size_t>(
      static_cast<std::size_t>(std::ceil(survival_share * static_cast<double>(list.size()))),
      std::min<std::size_t>(2, list.size()), list.size());
  const double cut = score[list[pool_size - 1]];
  while (pool_size < list.size() && score[list[pool_size]] == cut) ++pool_size;
  return pool_size;
}

}  // namespace

Result<Neat> Neat::Start(const NeatConfig& config, const Genome& seed, std::uint64_t seed_value) {
  if (Status problem = ValidateNeatConfig(config); !problem)
    return problem.failure().Within("NEAT config: ");
  if (Status problem = CheckGenome(seed); !problem)
    return problem.failure().Within("seed genome: ");

  RunState state;
  state.rng = Rng(seed_value);
  state.threshold = config.initial_threshold;
  if (config.search == SearchMode::kNovelty)
    state.novelty_threshold = config.novelty.initial_threshold_m;
  for (const NodeGene& node : seed.nodes) {
    state.innovations.next_node_id = std::max(state.innovations.next_node_id, node.id + 1);
  }
  for (const ConnectionGene& gene : seed.connections) {
    state.innovations.next_innovation =
        std::max(state.innovations.next_innovation, gene.innovation + 1);
  }

  // The first generation: the seed with random weights, mutated initial_mutations times, per
  // member.
  for (std::uint32_t i = 0; i < config.population_size; ++i) {
    Genome genome = seed;
    for (ConnectionGene& gene : genome.connections) {
      gene.weight = state.rng.Uniform(-config.seed_weight_range, config.seed_weight_range);
    }
    for (std::uint32_t m = 0; m < config.initial_mutations; ++m)
      MutateAsexual(genome, state.innovations, config, state.rng);
    genome.id = state.next_genome_id++;
    state.population.push_back(Individual{.genome = std::move(genome)});
  }
  Speciate(state.population, state.species, state.threshold, config, 0, state.next_species_id);
  return Neat(config, std::move(state));
}

Result<Neat> Neat::Restore(const NeatConfig& config, RunState state) {
  if (Status problem = ValidateNeatConfig(config); !problem)
    return problem.failure().Within("NEAT config: ");
  if (state.population.size() != config.population_size) {
    return Error{"run state: population of " + std::to_string(state.population.size()) +
                 ", but the config asks for " + std::to_string(config.population_size)};
  }
  if (state.rng.state() == Rng::State{}) return Error{"run state: random generator is all zero"};

  const InnovationRecords& records = state.innovations;
  const auto check = [&](const Genome& genome, const std::string& where) -> Status {
    if (Status problem = CheckGenome(genome); !problem)
      return problem.failure().Within(where + ": ");
    if (genome.id >= state.next_genome_id)
      return Error{where + ": genome id not below its counter"};
    for (const NodeGene& node : genome.nodes) {
      if (node.id >= records.next_node_id) return Error{where + ": node id not below its counter"};
    }
    for (const ConnectionGene& gene : genome.connections) {
      if (gene.innovation >= records.next_innovation) {
        return Error{where + ": innovation number not below its counter"};
      }
    }
    return Status::Ok();
  };

  // This generation's innovation records must lie below the counters, or a later change would
  // be numbered twice.
  for (const auto& [link, innovation] : records.links) {
    if (innovation >= records.next_innovation || link.first >= records.next_node_id ||
        link.second >= records.next_node_id) {
      return Error{"run state: link record " + std::to_string(link.first) + " -> " +
                   std::to_string(link.second) + " not below the counters"};
    }
  }
  for (const auto& [split, numbers] : records.splits) {
    if (split >= records.next_innovation || numbers.node >= records.next_node_id ||
        numbers.in_innovation >= records.next_innovation ||
        numbers.out_innovation >= records.next_innovation) {
      return Error{"run state: split record of innovation " + std::to_string(split) +
                   " not below the counters"};
    }
  }

  std::map<std::uint32_t, std::size_t> members;  // By species id.
  for (std::size_t s = 0; s < state.species.size(); ++s) {
    const Species& species = state.species[s];
    const std::string where = "run state: species " + std::to_string(species.id);
    if (s > 0 && species.id <= state.species[s - 1].id) return Error{where + ": out of id order"};
    if (species.id >= state.next_species_id) return Error{where + ": id not below its counter"};
    if (species.last_improvement_generation > state.generation) {
      return Error{where + ": last improved at generation " +
                   std::to_string(species.last_improvement_generation) + ", after the run's " +
                   std::to_string(state.generation)};
    }
    if (Status problem = check(species.representative, where); !problem) return problem.failure();
    members[species.id] = 0;
  }
  for (std::size_t i = 0; i < state.population.size(); ++i) {
    const Individual& individual = state.population[i];
    const std::string where = "run state: individual " + std::to_string(i);
    if (Status problem = check(individual.genome, where); !problem) return problem.failure();
    const auto species = members.find(individual.species);
    if (species == members.end()) {
      return Error{where + ": unknown species " + std::to_string(individual.species)};
    }
    ++species->second;
    if (individual.fitness && !std::isfinite(*individual.fitness)) {
      return Error{where + ": fitness is not finite"};
    }
  }
  for (const auto& [id, count] : members) {
    if (count == 0) return Error{"run state: species " + std::to_string(id) + " has no members"};
  }
  for (const std::vector<double>& behaviour : state.novelty_archive) {
    if (behaviour.empty() || behaviour.size() != state.novelty_archive[0].size() ||
        !AllFinite(behaviour)) {
      return Error{
          "run state: the novelty archive's behaviours are not all of one length and "
          "finite"};
    }
  }
  if (config.search == SearchMode::kNovelty &&
      !(std::isfinite(state.novelty_threshold) && state.novelty_threshold > 0.0)) {
    return Error{"run state: the novelty threshold must be finite and > 0"};
  }
  for (std::size_t e = 0; e < state.elites.size(); ++e) {
    const Elite& elite = state.elites[e];
    const std::string where = "run state: elite of cell " + std::to_string(elite.cell);
    if (elite.cell >= config.map_elites.cells()) return Error{where + ": no such cell"};
    if (e > 0 && elite.cell <= state.elites[e - 1].cell) return Error{where + ": out of order"};
    if (!std::isfinite(elite.fitness) || !std::isfinite(elite.objective))
      return Error{where + ": fitness or objective is not finite"};
    if (Status problem = check(elite.genome, where); !problem) return problem.failure();
  }
  return Neat(config, std::move(state));
}

std::vector<Job> Neat::PendingJobs() const {
  std::vector<Job> jobs;
  for (std::uint32_t i = 0; i < state_.population.size(); ++i) {
    const Individual& individual = state_.population[i];
    if (!individual.fitness) jobs.push_back({{state_.generation, i}, &individual.genome});
  }
  return jobs;
}

Result<ReportOutcome> Neat::Report(const JobKey& key, double fitness) {
  return Report(key, Assessment{fitness, fitness, {}, {}});
}

Result<ReportOutcome> Neat::Report(const JobKey& key, const Assessment& assessment) {
  const double fitness = assessment.fitness;
  if (key.generation < state_.generation) return ReportOutcome::kStale;
  if (key.generation > state_.generation) {
    return Error{Describe(key) + ": the run is at generation " + std::to_string(state_.generation)};
  }
  if (key.individual >= state_.population.size()) {
    return Error{Describe(key) + ": the population has " +
                 std::to_string(state_.population.size()) + " individuals"};
  }
  if (!std::isfinite(fitness)) {
    return Error{Describe(key) + ": fitness " + std::to_string(fitness) + " is not finite"};
  }
  Individual& individual = state_.population[key.individual];
  if (individual.fitness) {
    if (*individual.fitness == fitness) return ReportOutcome::kAlreadyRecorded;
    return Error{Describe(key) + ": fitness " + std::to_string(fitness) + " differs from the " +
                 std::to_string(*individual.fitness) + " recorded before"};
  }
  if (!std::isfinite(assessment.objective) || !AllFinite(assessment.behaviour) ||
      !std::isfinite(assessment.niche[0]) || !std::isfinite(assessment.niche[1])) {
    return Error{Describe(key) + ": an objective or descriptor is not finite"};
  }
  if (config_.search == SearchMode::kNovelty) {
    if (assessment.behaviour.empty()) return Error{Describe(key) + ": novelty needs a behaviour"};
    std::size_t length = state_.novelty_archive.empty() ? 0 : state_.novelty_archive[0].size();
    for (const Individual& other : state_.population) {
      if (other.fitness) length = other.behaviour.size();
    }
    if (length != 0 && assessment.behaviour.size() != length) {
      return Error{Describe(key) + ": a behaviour of " +
                   std::to_string(assessment.behaviour.size()) + " values, the others have " +
                   std::to_string(length)};
    }
  }
  individual.fitness = fitness;
  individual.objective = assessment.objective;
  individual.behaviour = assessment.behaviour;
  individual.niche = assessment.niche;
  individual.barred_from_grid = assessment.barred_from_grid;
  return ReportOutcome::kRecorded;
}

Status Neat::Retract(const JobKey& key) {
  if (key.generation != state_.generation || key.individual >= state_.population.size()) {
    return Error{Describe(key) + ": not a job of generation " + std::to_string(state_.generation)};
  }
  state_.population[key.individual].fitness.reset();
  return Status::Ok();
}

bool Neat::Complete() const {
  return std::all_of(state_.population.begin(), state_.population.end(),
                     [](const Individual& individual) { return individual.fitness.has_value(); });
}

Result<GenerationStats> Neat::Advance() {
  const std::vector<Individual>& population = state_.population;
  if (!Complete()) {
    const std::size_t missing = PendingJobs().size();
    return Error{"generation " + std::to_string(state_.generation) + ": " +
                 std::to_string(missing) + " of " + std::to_string(population.size()) +
                 " results are not in"};
  }

  // Statistics of the generation; the champion is the fittest, the first of equals.
  std::size_t champion = 0;
  double sum = 0.0;
  for (std::size_t i = 0; i < population.size(); ++i) {
    sum += *population[i].fitness;
    if (*population[i].fitness > *population[champion].fitness) champion = i;
  }
  const Individual& best = population[champion];
  state_.evaluations += population.size();
  GenerationStats stats;
  stats.generation = state_.generation;
  stats.best_fitness = *best.fitness;
  stats.mean_fitness = sum / static_cast<double>(population.size());
  stats.species = static_cast<std::uint32_t>(state_.species.size());
  stats.threshold = state_.threshold;
  stats.champion_id = best.genome.id;
  stats.champion_hidden_nodes = CountHidden(best.genome);
  stats.champion_enabled_connections = CountEnabled(best.genome);
  stats.evaluations = state_.evaluations;
  if (!state_.best_genome || *best.fitness > state_.best_fitness) {
    state_.best_genome = best.genome;
    state_.best_fitness = *best.fitness;
  }

  // The next generation, speciated by the threshold moved towards the target count.
  state_.innovations.StartGeneration();
  std::vector<Individual> next;
  if (config_.search == SearchMode::kMapElites) {
    next = BreedFromGrid(stats);
  } else {
    const std::vector<double> score = SelectionScores(stats);
    next = Reproduce(score, stats);
  }
  state_.threshold = AdjustThreshold(state_.threshold, stats.species, config_);
  state_.population = std::move(next);
  ++state_.generation;
  Speciate(state_.population, state_.species, state_.threshold, config_, state_.generation,
           state_.next_species_id);
  state_.history.push_back(stats);
  return stats;
}

std::vector<double> Neat::SelectionScores(GenerationStats& stats) {
  const std::vector<Individual>& population = state_.population;
  std::vector<double> objective;
  objective.reserve(population.size());
  for (const Individual& individual : population) objective.push_back(individual.objective);
  if (config_.search != SearchMode::kNovelty) return objective;

  std::vector<Behaviour> behaviours;
  behaviours.reserve(population.size());
  for (const Individual& individual : population) behaviours.push_back(individual.behaviour);
  const std::vector<double> novelty =
      Novelty(behaviours, state_.novelty_archive, config_.novelty.neighbours);
  stats.novelty_threshold = state_.novelty_threshold;
  std::uint32_t added = 0;
  state_.novelty_threshold = GrowArchive(behaviours, novelty, state_.novelty_threshold,
                                         config_.novelty, state_.novelty_archive, added);
  stats.archive_size = static_cast<std::uint32_t>(state_.novelty_archive.size());
  return NoveltyScores(novelty, objective, config_.novelty.fitness_weight);
}

std::vector<Individual> Neat::BreedFromGrid(GenerationStats& bred) {
  const std::vector<Individual>& population = state_.population;
  for (const Individual& individual : population) {
    if (individual.barred_from_grid) continue;
    PlaceElite(state_.elites, Elite{CellOf(individual.niche, config_.map_elites), individual.genome,
                                    *individual.fitness, individual.objective, individual.niche});
  }
  bred.archive_size = static_cast<std::uint32_t>(state_.elites.size());
  bred.coverage = Coverage(state_.elites, config_.map_elites);
  bred.qd_score = QdScore(state_.elites);

  Rng& rng = state_.rng;
  std::vector<Individual> next;
  next.reserve(config_.population_size);
  for (std::uint32_t i = 0; i < config_.population_size; ++i) {
    // A grid that admits only walkers is empty until one walks: breed from the generation.
    Genome child = state_.elites.empty() ? population[rng.Below(population.size())].genome
                                         : state_.elites[rng.Below(state_.elites.size())].genome;
    MutateAsexual(child, state_.innovations, config_, rng);
    child.id = state_.next_genome_id++;
    next.push_back(Individual{.genome = std::move(child)});
  }
  bred.mutation_offspring = config_.population_size;

  // Species only describe the population here; each is represented by one of its members.
  std::map<std::uint32_t, std::vector<std::size_t>> members;
  for (std::size_t i = 0; i < population.size(); ++i) members[population[i].species].push_back(i);
  for (Species& species : state_.species) {
    const std::vector<std::size_t>& list = members[species.id];
    species.representative = population[list[rng.Below(list.size())]].genome;
  }
  return next;
}

std::vector<Individual> Neat::Reproduce(const std::vector<double>& score, GenerationStats& bred) {
  const std::vector<Individual>& population = state_.population;
  std::vector<Species>& species = state_.species;
  const std::vector<std::vector<std::size_t>> members =
      MembersBySpecies(population, species, score);
  std::size_t champion_species = 0;
  while (species[champion_species].id != population[Best(score)].species) ++champion_species;

  // Selection weights: scores raised so that the lowest is not negative. A species of one
  // draws its crossover mate from all of them.
  double lowest = 0.0;
  for (const double value : score) lowest = std::min(lowest, value);
  std::vector<double> raised(population.size());
  for (std::size_t i = 0; i < population.size(); ++i) raised[i] = score[i] - lowest;

  const std::vector<std::uint32_t> offspring = AllotBySpecies(members, score, champion_species);
  std::vector<Individual> next;
  next.reserve(config_.population_size);
  for (std::size_t s = 0; s < species.size(); ++s) {
    BreedSpecies(members[s], offspring[s], s == champion_species, score, raised, next, bred);
  }

  // Species that breed go on, represented by a random member of this generation.
  std::size_t kept = 0;
  for (std::size_t s = 0; s < species.size(); ++s) {
    if (offspring[s] == 0) continue;
    species[s].representative = population[members[s][state_.rng.Below(members[s].size())]].genome;
    if (kept != s) species[kept] = std::move(species[s]);
    ++kept;
  }
  species.resize(kept);
  return next;
}

std::vector<std::uint32_t> Neat::AllotBySpecies(
    const std::vector<std::vector<std::size_t>>& members, const std::vector<double>& score,
    std::size_t champion_species) {
  std::vector<Species>& species = state_.species;
  const std::uint32_t generation = state_.generation;
  std::vector<std::vector<double>> member_score(species.size());
  std::vector<bool> eligible(species.size(), false);
  for (std::size_t s = 0; s < species.size(); ++s) {
    for (std::size_t i : members[s]) member_score[s].push_back(score[i]);
    const double top = member_score[s].front();
    if (!species[s].best_fitness || top > *species[s].best_fitness) {
      species[s].best_fitness = top;
      species[s].last_improvement_generation = generation;
    }
    eligible[s] = s == champion_species || generation - species[s].last_improvement_generation <
                                               config_.stagnation_generations;
  }
  return AllotOffspring(SharedFitness(member_score), eligible, config_.population_size,
                        champion_species);
}

void Neat::BreedSpecies(const std::vector<std::size_t>& list, std::uint32_t count,
                        bool holds_champion, const std::vector<double>& score,
                        const std::vector<double>& raised, std::vector<Individual>& next,
                        GenerationStats& bred) {
  if (count == 0) return;
  const std::vector<Individual>& population = state_.population;
  Rng& rng = state_.rng;

  // Elites: the best members unchanged (the champion is first in its species).
  auto elites = static_cast<std::uint32_t>(std::lround(config_.elitism * count));
  if (holds_champion) elites = std::max(elites, 1U);
  elites = std::min({elites, count, static_cast<std::uint32_t>(list.size())});
  for (std::uint32_t e = 0; e < elites; ++e) {
    next.push_back(Individual{.genome = population[list[e]].genome});
  }
  bred.elites += elites;

  const std::size_t pool_size = ParentPoolSize(list, score, config_.survival_share);
  std::vector<double> weight(pool_size);
  for (std::size_t p = 0; p < pool_size; ++p) weight[p] = raised[list[p]];
  for (std::uint32_t k = elites; k < count; ++k) {
    Genome child;
    if (rng.Chance(config_.crossover_share)) {
      // Crossover of two different parents, without mutation; the fitter first, between
      // equals the smaller, then the first drawn.
      const std::size_t pick = Select(weight, pool_size, rng);
      const std::size_t first = list[pick];
      const std::size_t mate =
          pool_size >= 2 ? list[Select(weight, pick, rng)] : Select(raised, first, rng);
      const Genome& a = population[first].genome;
      const Genome& b = population[mate].genome;
      const bool a_fitter = score[first] != score[mate]
                                ? score[first] > score[mate]
                                : a.connections.size() <= b.connections.size();
      child = a_fitter ? Crossover(a, b, config_.reenable_probability, rng)
                       : Crossover(b, a, config_.reenable_probability, rng);
      ++bred.crossover_offspring;
    } else {
      child = population[list[Select(weight, pool_size, rng)]].genome;
      MutateAsexual(child, state_.innovations, config_, rng);
      ++bred.mutation_offspring;
    }
    child.id = state_.next_genome_id++;
    next.push_back(Individual{.genome = std::move(child)});
  }
}

}  // namespace ribo
