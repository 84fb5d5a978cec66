// Tests of the NEAT schema conversion: config defaults, and save and restore of a whole run.
#include "master/neat/neat_proto.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "master/domains/xor.h"
#include "master/neat/in_process.h"
#include "tests/support/schema_walk.h"

namespace ribo {

namespace pb = ::ribo::v1;
namespace {

Result<double> XorFitness(const Genome& genome) {
  const Result<Score> score = ScoreXor(genome);
  if (!score) return score.failure();
  return score->fitness;
}

// Through bytes, as a journal would store it.
Result<Neat> SaveAndRestore(const Neat& run) {
  std::string bytes;
  EXPECT_TRUE(SaveRun(run).SerializeToString(&bytes));
  pb::RunState message;
  EXPECT_TRUE(message.ParseFromString(bytes));
  return RestoreRun(message);
}

TEST(NeatConfigProto, SchemaDefaultsAreTheStructDefaults) {
  const Result<NeatConfig> config = NeatConfigFromProto(pb::NeatConfig());
  ASSERT_TRUE(config.ok()) << config.error();
  EXPECT_EQ(*config, NeatConfig{});
  EXPECT_EQ(config->population_size, 100U);
  EXPECT_EQ(config->elitism, 0.1);
  EXPECT_EQ(config->crossover_share, 0.5);
  EXPECT_EQ(config->weight_mutation_probability, 0.75);
  EXPECT_EQ(config->add_link_probability, 0.1);
  EXPECT_EQ(config->add_node_probability, 0.05);
  EXPECT_EQ(config->excess_coefficient, 1.0);
  EXPECT_EQ(config->disjoint_coefficient, 1.0);
  EXPECT_EQ(config->weight_coefficient, 0.1);
  EXPECT_EQ(config->reenable_probability, 0.25);
}

TEST(NeatConfigProto, RoundTripsEveryFieldAndRejectsBadValues) {
  // Every field off its default, found by walking the descriptor: a field added to the schema
  // but not to the conversion fails here.
  pb::NeatConfig message;
  testing::SetUnsetFieldsOffDefault(&message);
  ASSERT_THAT(testing::FieldsAtDefault(message), ::testing::IsEmpty());
  const Result<NeatConfig> config = NeatConfigFromProto(message);
  ASSERT_TRUE(config.ok()) << config.error();
  EXPECT_EQ(testing::Differences(message, NeatConfigToProto(*config)), "");

  pb::NeatConfig bad;
  bad.set_add_node_probability(1.5);
  const Result<NeatConfig> refused = NeatConfigFromProto(bad);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().find("add_node_probability"), std::string::npos);
}

TEST(RunStateProto, ARestoredRunContinuesExactlyAsTheUninterruptedOne) {
  NeatConfig config;
  config.population_size = 60;
  Neat uninterrupted = Neat::Start(config, XorSeedGenome(), 21).value();
  Neat first_half = Neat::Start(config, XorSeedGenome(), 21).value();
  for (int g = 0; g < 12; ++g) {
    ASSERT_TRUE(EvaluateGeneration(uninterrupted, XorFitness).ok());
    ASSERT_TRUE(EvaluateGeneration(first_half, XorFitness).ok());
  }
  Result<Neat> restored = SaveAndRestore(first_half);
  ASSERT_TRUE(restored.ok()) << restored.error();
  EXPECT_EQ(restored->state(), first_half.state());
  EXPECT_EQ(restored->config(), config);
  for (int g = 0; g < 12; ++g) {
    ASSERT_TRUE(EvaluateGeneration(uninterrupted, XorFitness).ok());
    ASSERT_TRUE(EvaluateGeneration(restored.value(), XorFitness).ok());
  }
  EXPECT_EQ(restored->state(), uninterrupted.state());
  EXPECT_EQ(SaveRun(*restored).SerializeAsString(), SaveRun(uninterrupted).SerializeAsString());
}

TEST(RunStateProto, SavesAGenerationHalfEvaluated) {
  Neat uninterrupted = Neat::Start(NeatConfig{}, XorSeedGenome(), 22).value();
  Neat interrupted = Neat::Start(NeatConfig{}, XorSeedGenome(), 22).value();
  for (int g = 0; g < 3; ++g) {
    ASSERT_TRUE(EvaluateGeneration(uninterrupted, XorFitness).ok());
    ASSERT_TRUE(EvaluateGeneration(interrupted, XorFitness).ok());
  }
  const std::vector<Job> jobs = interrupted.PendingJobs();
  for (std::size_t i = 0; i < jobs.size(); i += 2) {
    ASSERT_TRUE(interrupted.Report(jobs[i].key, XorFitness(*jobs[i].genome).value()).ok());
  }
  Result<Neat> restored = SaveAndRestore(interrupted);
  ASSERT_TRUE(restored.ok()) << restored.error();
  EXPECT_EQ(restored->PendingJobs().size(), jobs.size() / 2);
  for (int g = 0; g < 5; ++g) {
    ASSERT_TRUE(EvaluateGeneration(uninterrupted, XorFitness).ok());
    ASSERT_TRUE(EvaluateGeneration(restored.value(), XorFitness).ok());
  }
  EXPECT_EQ(restored->state(), uninterrupted.state());
}

// XOR's fitness, a behaviour and a niche from the genome: what the search modes need.
Result<Assessment> XorAssessment(const Genome& genome) {
  const Result<double> fitness = XorFitness(genome);
  if (!fitness) return fitness.failure();
  double weights = 0.0;
  for (const ConnectionGene& gene : genome.connections) weights += std::fabs(gene.weight);
  return Assessment{*fitness,
                    *fitness - weights,
                    {weights, static_cast<double>(genome.connections.size())},
                    {std::fmod(weights, 1.0), static_cast<double>(genome.nodes.size()) / 20.0}};
}

class SearchModeProto : public ::testing::TestWithParam<SearchMode> {};

TEST_P(SearchModeProto, ARestoredRunContinuesExactly) {
  NeatConfig config;
  config.population_size = 30;
  config.search = GetParam();
  config.graded_rejection = true;
  config.novelty.initial_threshold_m = 0.3;
  config.map_elites.fold_bins = 7;
  Neat uninterrupted = Neat::Start(config, XorSeedGenome(), 24).value();
  Neat interrupted = Neat::Start(config, XorSeedGenome(), 24).value();
  for (int g = 0; g < 5; ++g) {
    ASSERT_TRUE(AssessGeneration(uninterrupted, XorAssessment).ok());
    ASSERT_TRUE(AssessGeneration(interrupted, XorAssessment).ok());
  }
  // Stopped half way through a generation, with the archive or grid saved too.
  const std::vector<Job> jobs = interrupted.PendingJobs();
  for (std::size_t i = 0; i < jobs.size(); i += 2) {
    ASSERT_TRUE(interrupted.Report(jobs[i].key, XorAssessment(*jobs[i].genome).value()).ok());
  }
  Result<Neat> restored = SaveAndRestore(interrupted);
  ASSERT_TRUE(restored.ok()) << restored.error();
  EXPECT_EQ(restored->state(), interrupted.state());
  EXPECT_EQ(restored->config(), config);
  for (int g = 0; g < 5; ++g) {
    ASSERT_TRUE(AssessGeneration(uninterrupted, XorAssessment).ok());
    ASSERT_TRUE(AssessGeneration(restored.value(), XorAssessment).ok());
  }
  EXPECT_EQ(restored->state(), uninterrupted.state());
  EXPECT_EQ(SaveRun(*restored).SerializeAsString(), SaveRun(uninterrupted).SerializeAsString());
  if (GetParam() == SearchMode::kNovelty) {
    EXPECT_FALSE(restored->state().novelty_archive.empty());
  }
  if (GetParam() == SearchMode::kMapElites) {
    EXPECT_FALSE(restored->state().elites.empty());
  }
}

TEST(RunStateProto, KeepsWhoIsBarredFromTheGrid) {
  NeatConfig config;
  config.population_size = 10;
  config.search = SearchMode::kMapElites;
  config.map_elites.admit_rejected = false;
  Neat run = Neat::Start(config, XorSeedGenome(), 25).value();
  const std::vector<Job> jobs = run.PendingJobs();
  for (std::size_t i = 0; i < jobs.size(); i += 2) {
    Assessment a = XorAssessment(*jobs[i].genome).value();
    a.barred_from_grid = i % 4 == 0;
    ASSERT_TRUE(run.Report(jobs[i].key, a).ok());
  }
  EXPECT_TRUE(run.state().population[0].barred_from_grid);
  EXPECT_FALSE(run.state().population[2].barred_from_grid);
  Result<Neat> restored = SaveAndRestore(run);
  ASSERT_TRUE(restored.ok()) << restored.error();
  EXPECT_EQ(restored->state(), run.state());
  EXPECT_FALSE(restored->config().map_elites.admit_rejected);
}

INSTANTIATE_TEST_SUITE_P(EveryMode, SearchModeProto,
                         ::testing::Values(SearchMode::kObjective, SearchMode::kNovelty,
                                           SearchMode::kMapElites));

TEST(RunStateProto, APaperRunSavesNoSearchField) {
  const Neat run = Neat::Start(NeatConfig{}, XorSeedGenome(), 25).value();
  const pb::RunState saved = SaveRun(run);
  EXPECT_FALSE(saved.config().has_search());
  EXPECT_FALSE(saved.config().has_novelty());
  EXPECT_FALSE(saved.config().has_map_elites());
  EXPECT_FALSE(saved.config().has_graded_rejection());
  EXPECT_FALSE(saved.has_novelty_threshold());
}

TEST(RunStateProto, RefusesABadArchiveOrGrid) {
  NeatConfig config;
  config.population_size = 20;
  config.search = SearchMode::kMapElites;
  Neat grid_run = Neat::Start(config, XorSeedGenome(), 26).value();
  ASSERT_TRUE(AssessGeneration(grid_run, XorAssessment).ok());
  const pb::RunState grid = SaveRun(grid_run);
  ASSERT_GE(grid.elites_size(), 2);
  pb::RunState outside = grid;
  outside.mutable_elites(0)->set_cell(config.map_elites.cells());
  EXPECT_FALSE(RestoreRun(outside).ok());
  pb::RunState unordered = grid;
  unordered.mutable_elites()->SwapElements(0, 1);
  EXPECT_FALSE(RestoreRun(unordered).ok());
  pb::RunState three = grid;
  three.mutable_elites(0)->add_niche(1.0);
  EXPECT_FALSE(RestoreRun(three).ok());

  config.search = SearchMode::kNovelty;
  Neat novelty_run = Neat::Start(config, XorSeedGenome(), 26).value();
  for (int g = 0; g < 3; ++g) ASSERT_TRUE(AssessGeneration(novelty_run, XorAssessment).ok());
  const pb::RunState novelty = SaveRun(novelty_run);
  ASSERT_GE(novelty.novelty_archive_size(), 2);
  pb::RunState ragged = novelty;
  ragged.mutable_novelty_archive(1)->add_behaviour(1.0);
  EXPECT_FALSE(RestoreRun(ragged).ok());
  pb::RunState no_threshold = novelty;
  no_threshold.clear_novelty_threshold();
  EXPECT_FALSE(RestoreRun(no_threshold).ok());
}

TEST(RunStateProto, RefusesAnInconsistentState) {
  const Neat run = Neat::Start(NeatConfig{}, XorSeedGenome(), 23).value();
  const pb::RunState good = SaveRun(run);

  pb::RunState short_rng = good;
  short_rng.mutable_rng_state()->RemoveLast();
  EXPECT_FALSE(RestoreRun(short_rng).ok());

  pb::RunState wrong_size = good;
  wrong_size.mutable_config()->set_population_size(50);
  EXPECT_FALSE(RestoreRun(wrong_size).ok());

  pb::RunState unknown_species = good;
  unknown_species.mutable_population(4)->set_species(1000);
  const Result<Neat> refused = RestoreRun(unknown_species);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().find("individual 4"), std::string::npos) << refused.error();

  pb::RunState stale_counter = good;
  stale_counter.set_next_innovation(1);
  EXPECT_FALSE(RestoreRun(stale_counter).ok());

  pb::RunState bad_genome = good;
  bad_genome.mutable_population(2)->mutable_genome()->mutable_nodes(0)->clear_kind();
  EXPECT_FALSE(RestoreRun(bad_genome).ok());

  // A record of this generation numbered at or above the counter would be given out twice.
  ASSERT_GT(good.link_innovations_size(), 0);
  pb::RunState stale_link = good;
  stale_link.mutable_link_innovations(0)->set_innovation(good.next_innovation());
  const Result<Neat> link_refused = RestoreRun(stale_link);
  ASSERT_FALSE(link_refused.ok());
  EXPECT_NE(link_refused.error().find("link record"), std::string::npos) << link_refused.error();

  ASSERT_GT(good.split_innovations_size(), 0);
  pb::RunState stale_split = good;
  stale_split.mutable_split_innovations(0)->set_node(good.next_node_id());
  EXPECT_FALSE(RestoreRun(stale_split).ok());

  pb::RunState future_improvement = good;
  future_improvement.mutable_species(0)->set_last_improvement_generation(good.generation() + 1);
  const Result<Neat> future_refused = RestoreRun(future_improvement);
  ASSERT_FALSE(future_refused.ok());
  EXPECT_NE(future_refused.error().find("last improved"), std::string::npos)
      << future_refused.error();
}

}  // namespace
}  // namespace ribo
