// NEAT schema <-> struct conversion, checked where bytes become values.
#include "master/neat/neat_proto.h"

#include <array>
#include <string>
#include <utility>

#include "common/proto/convert.h"

namespace ribo {

namespace pb = ::ribo::v1;
namespace {

Result<Genome> GenomeFrom(const pb::Genome& message, const std::string& where) {
  Result<Genome> genome = GenomeFromProto(message);
  if (!genome) return genome.failure().Within(where + ": ");
  return genome;
}

// Two values, or none (the default, both 0).
Result<std::array<double, 2>> NicheFrom(const google::protobuf::RepeatedField<double>& values,
                                        const std::string& where) {
  if (values.empty()) return std::array<double, 2>{};
  if (values.size() != 2) {
    return Error{where + ": niche has " + std::to_string(values.size()) + " values, not 2"};
  }
  return std::array<double, 2>{values[0], values[1]};
}

pb::GenerationStats StatsToProto(const GenerationStats& s) {
  pb::GenerationStats m;
  m.set_generation(s.generation);
  m.set_best_fitness(s.best_fitness);
  m.set_mean_fitness(s.mean_fitness);
  m.set_species(s.species);
  m.set_threshold(s.threshold);
  m.set_champion_id(s.champion_id);
  m.set_champion_hidden_nodes(s.champion_hidden_nodes);
  m.set_champion_enabled_connections(s.champion_enabled_connections);
  m.set_evaluations(s.evaluations);
  m.set_elites(s.elites);
  m.set_crossover_offspring(s.crossover_offspring);
  m.set_mutation_offspring(s.mutation_offspring);
  // The search modes' figures only where a mode made them, so that a paper run's checkpoint
  // keeps its bytes.
  if (s.archive_size != 0) m.set_archive_size(s.archive_size);
  if (s.novelty_threshold != 0.0) m.set_novelty_threshold(s.novelty_threshold);
  if (s.coverage != 0.0) m.set_coverage(s.coverage);
  if (s.qd_score != 0.0) m.set_qd_score(s.qd_score);
  return m;
}

GenerationStats StatsFromProto(const pb::GenerationStats& m) {
  GenerationStats s;
  s.generation = m.generation();
  s.best_fitness = m.best_fitness();
  s.mean_fitness = m.mean_fitness();
  s.species = m.species();
  s.threshold = m.threshold();
  s.champion_id = m.champion_id();
  s.champion_hidden_nodes = m.champion_hidden_nodes();
  s.champion_enabled_connections = m.champion_enabled_connections();
  s.evaluations = m.evaluations();
  s.elites = m.elites();
  s.crossover_offspring = m.crossover_offspring();
  s.mutation_offspring = m.mutation_offspring();
  s.archive_size = m.archive_size();
  s.novelty_threshold = m.novelty_threshold();
  s.coverage = m.coverage();
  s.qd_score = m.qd_score();
  return s;
}

}  // namespace

Result<NeatConfig> NeatConfigFromProto(const pb::NeatConfig& m) {
  NeatConfig config;
  config.population_size = m.population_size();
  config.elitism = m.elitism();
  config.crossover_share = m.crossover_share();
  config.survival_share = m.survival_share();
  config.weight_mutation_probability = m.weight_mutation_probability();
  config.add_link_probability = m.add_link_probability();
  config.add_node_probability = m.add_node_probability();
  config.weight_replacement_probability = m.weight_replacement_probability();
  config.weight_perturbation_sd = m.weight_perturbation_sd();
  config.weight_limit = m.weight_limit();
  config.new_weight_range = m.new_weight_range();
  config.seed_weight_range = m.seed_weight_range();
  config.initial_mutations = m.initial_mutations();
  config.reenable_probability = m.reenable_probability();
  config.excess_coefficient = m.excess_coefficient();
  config.disjoint_coefficient = m.disjoint_coefficient();
  config.weight_coefficient = m.weight_coefficient();
  config.normalize_distance = m.normalize_distance();
  config.normalization_min_genes = m.normalization_min_genes();
  config.initial_threshold = m.initial_threshold();
  config.threshold_step = m.threshold_step();
  config.min_threshold = m.min_threshold();
  config.target_species = m.target_species();
  config.stagnation_generations = m.stagnation_generations();
  switch (m.search()) {
    case pb::OBJECTIVE:
      config.search = SearchMode::kObjective;
      break;
    case pb::NOVELTY:
      config.search = SearchMode::kNovelty;
      break;
    case pb::MAP_ELITES:
      config.search = SearchMode::kMapElites;
      break;
    default:
      return Error{"neat.search must be OBJECTIVE, NOVELTY or MAP_ELITES"};
  }
  const pb::NoveltyConfig& novelty = m.novelty();
  config.novelty.neighbours = novelty.neighbours();
  config.novelty.initial_threshold_m = novelty.initial_threshold_m();
  config.novelty.max_additions = novelty.max_additions();
  config.novelty.threshold_raise = novelty.threshold_raise();
  config.novelty.threshold_fall = novelty.threshold_fall();
  config.novelty.fitness_weight = novelty.fitness_weight();
  config.map_elites.height_bins = m.map_elites().height_bins();
  config.map_elites.max_height_ratio = m.map_elites().max_height_ratio();
  config.map_elites.fold_bins = m.map_elites().fold_bins();
  config.map_elites.admit_rejected = m.map_elites().admit_rejected();
  config.graded_rejection = m.graded_rejection();
  if (Status problem = ValidateNeatConfig(config); !problem)
    return problem.failure().Within("neat.");
  return config;
}

pb::NeatConfig NeatConfigToProto(const NeatConfig& c) {
  pb::NeatConfig m;
  m.set_population_size(c.population_size);
  m.set_elitism(c.elitism);
  m.set_crossover_share(c.crossover_share);
  m.set_survival_share(c.survival_share);
  m.set_weight_mutation_probability(c.weight_mutation_probability);
  m.set_add_link_probability(c.add_link_probability);
  m.set_add_node_probability(c.add_node_probability);
  m.set_weight_replacement_probability(c.weight_replacement_probability);
  m.set_weight_perturbation_sd(c.weight_perturbation_sd);
  m.set_weight_limit(c.weight_limit);
  m.set_new_weight_range(c.new_weight_range);
  m.set_seed_weight_range(c.seed_weight_range);
  m.set_initial_mutations(c.initial_mutations);
  m.set_reenable_probability(c.reenable_probability);
  m.set_excess_coefficient(c.excess_coefficient);
  m.set_disjoint_coefficient(c.disjoint_coefficient);
  m.set_weight_coefficient(c.weight_coefficient);
  m.set_normalize_distance(c.normalize_distance);
  m.set_normalization_min_genes(c.normalization_min_genes);
  m.set_initial_threshold(c.initial_threshold);
  m.set_threshold_step(c.threshold_step);
  m.set_min_threshold(c.min_threshold);
  m.set_target_species(c.target_species);
  m.set_stagnation_generations(c.stagnation_generations);
  // The search fields only where they are not the paper's, so that a paper run's checkpoint
  // keeps its bytes.
  if (c.search == SearchMode::kNovelty) m.set_search(pb::NOVELTY);
  if (c.search == SearchMode::kMapElites) m.set_search(pb::MAP_ELITES);
  if (!(c.novelty == NoveltyConfig{})) {
    pb::NoveltyConfig& novelty = *m.mutable_novelty();
    novelty.set_neighbours(c.novelty.neighbours);
    novelty.set_initial_threshold_m(c.novelty.initial_threshold_m);
    novelty.set_max_additions(c.novelty.max_additions);
    novelty.set_threshold_raise(c.novelty.threshold_raise);
    novelty.set_threshold_fall(c.novelty.threshold_fall);
    novelty.set_fitness_weight(c.novelty.fitness_weight);
  }
  if (!(c.map_elites == MapElitesConfig{})) {
    pb::MapElitesConfig& grid = *m.mutable_map_elites();
    grid.set_height_bins(c.map_elites.height_bins);
    grid.set_max_height_ratio(c.map_elites.max_height_ratio);
    grid.set_fold_bins(c.map_elites.fold_bins);
    grid.set_admit_rejected(c.map_elites.admit_rejected);
  }
  if (c.graded_rejection) m.set_graded_rejection(true);
  return m;
}

pb::RunState SaveRun(const Neat& run) {
  pb::RunState message;
  SaveRun(run, &message);
  return message;
}

void SaveRun(const Neat& run, pb::RunState* out_state) {
  const RunState& s = run.state();
  pb::RunState& m = *out_state;
  m.Clear();
  *m.mutable_config() = NeatConfigToProto(run.config());
  m.set_generation(s.generation);
  for (const Individual& individual : s.population) {
    pb::Individual* out = m.add_population();
    GenomeToProto(individual.genome, out->mutable_genome());
    out->set_species(individual.species);
    if (!individual.fitness) continue;
    out->set_fitness(*individual.fitness);
    if (individual.objective != *individual.fitness) out->set_objective(individual.objective);
    for (const double value : individual.behaviour) out->add_behaviour(value);
    if (individual.niche != std::array<double, 2>{})
      out->mutable_niche()->Add(individual.niche.begin(), individual.niche.end());
    if (individual.barred_from_grid) out->set_barred_from_grid(true);
  }
  for (const Species& species : s.species) {
    pb::Species* out = m.add_species();
    out->set_id(species.id);
    GenomeToProto(species.representative, out->mutable_representative());
    if (species.best_fitness) out->set_best_fitness(*species.best_fitness);
    out->set_last_improvement_generation(species.last_improvement_generation);
  }
  m.set_threshold(s.threshold);
  for (const auto& [link, innovation] : s.innovations.links) {
    pb::LinkInnovation* out = m.add_link_innovations();
    out->set_from_node(link.first);
    out->set_to_node(link.second);
    out->set_innovation(innovation);
  }
  for (const auto& [split, numbers] : s.innovations.splits) {
    pb::SplitInnovation* out = m.add_split_innovations();
    out->set_split_innovation(split);
    out->set_node(numbers.node);
    out->set_in_innovation(numbers.in_innovation);
    out->set_out_innovation(numbers.out_innovation);
  }
  m.set_next_innovation(s.innovations.next_innovation);
  m.set_next_node_id(s.innovations.next_node_id);
  m.set_next_genome_id(s.next_genome_id);
  m.set_next_species_id(s.next_species_id);
  for (std::uint64_t word : s.rng.state()) m.add_rng_state(word);
  m.set_evaluations(s.evaluations);
  if (s.best_genome) {
    GenomeToProto(*s.best_genome, m.mutable_best_genome());
    m.set_best_fitness(s.best_fitness);
  }
  for (const GenerationStats& stats : s.history) *m.add_history() = StatsToProto(stats);
  for (const std::vector<double>& behaviour : s.novelty_archive) {
    m.add_novelty_archive()->mutable_behaviour()->Add(behaviour.begin(), behaviour.end());
  }
  if (s.novelty_threshold != 0.0) m.set_novelty_threshold(s.novelty_threshold);
  for (const Elite& elite : s.elites) {
    pb::Elite* out = m.add_elites();
    out->set_cell(elite.cell);
    GenomeToProto(elite.genome, out->mutable_genome());
    out->set_fitness(elite.fitness);
    out->set_objective(elite.objective);
    out->mutable_niche()->Add(elite.niche.begin(), elite.niche.end());
  }
}

Result<Neat> RestoreRun(const pb::RunState& m) {
  Result<NeatConfig> config = NeatConfigFromProto(m.config());
  if (!config) return config.failure().Within("run state: ");

  RunState s;
  s.generation = m.generation();
  for (int i = 0; i < m.population_size(); ++i) {
    const pb::Individual& in = m.population(i);
    Result<Genome> genome = GenomeFrom(in.genome(), "run state: population " + std::to_string(i));
    if (!genome) return genome.failure();
    Individual individual{.genome = std::move(genome).value(), .species = in.species()};
    if (in.has_fitness()) {
      individual.fitness = in.fitness();
      individual.objective = in.has_objective() ? in.objective() : in.fitness();
      individual.behaviour.assign(in.behaviour().begin(), in.behaviour().end());
      Result<std::array<double, 2>> niche =
          NicheFrom(in.niche(), "run state: population " + std::to_string(i));
      if (!niche) return niche.failure();
      individual.niche = *niche;
      individual.barred_from_grid = in.barred_from_grid();
    }
    s.population.push_back(std::move(individual));
  }
  for (const pb::Species& in : m.species()) {
    Result<Genome> representative =
        GenomeFrom(in.representative(), "run state: species " + std::to_string(in.id()));
    if (!representative) return representative.failure();
    Species species{in.id(), std::move(representative).value(), std::nullopt,
                    in.last_improvement_generation()};
    if (in.has_best_fitness()) species.best_fitness = in.best_fitness();
    s.species.push_back(std::move(species));
  }
  s.threshold = m.threshold();
  for (const pb::LinkInnovation& in : m.link_innovations()) {
    s.innovations.links[{in.from_node(), in.to_node()}] = in.innovation();
  }
  for (const pb::SplitInnovation& in : m.split_innovations()) {
    s.innovations.splits[in.split_innovation()] = {in.node(), in.in_innovation(),
                                                   in.out_innovation()};
  }
  s.innovations.next_innovation = m.next_innovation();
  s.innovations.next_node_id = m.next_node_id();
  s.next_genome_id = m.next_genome_id();
  s.next_species_id = m.next_species_id();
  Rng::State words{};
  if (m.rng_state_size() != static_cast<int>(words.size())) {
    return Error{"run state: rng_state has " + std::to_string(m.rng_state_size()) +
                 " words, expected " + std::to_string(words.size())};
  }
  for (std::size_t i = 0; i < words.size(); ++i) words[i] = m.rng_state(static_cast<int>(i));
  s.rng = Rng::FromState(words);
  s.evaluations = m.evaluations();
  if (m.has_best_genome()) {
    Result<Genome> best = GenomeFrom(m.best_genome(), "run state: best_genome");
    if (!best) return best.failure();
    s.best_genome = std::move(best).value();
    s.best_fitness = m.best_fitness();
  }
  for (const pb::GenerationStats& stats : m.history()) s.history.push_back(StatsFromProto(stats));
  for (const pb::ArchivedBehaviour& in : m.novelty_archive()) {
    s.novelty_archive.emplace_back(in.behaviour().begin(), in.behaviour().end());
  }
  s.novelty_threshold = m.novelty_threshold();
  for (const pb::Elite& in : m.elites()) {
    const std::string where = "run state: elite of cell " + std::to_string(in.cell());
    Result<Genome> genome = GenomeFrom(in.genome(), where);
    if (!genome) return genome.failure();
    Result<std::array<double, 2>> niche = NicheFrom(in.niche(), where);
    if (!niche) return niche.failure();
    s.elites.push_back(
        {in.cell(), std::move(genome).value(), in.fitness(), in.objective(), *niche});
  }
  return Neat::Restore(*config, std::move(s));
}

}  // namespace ribo
