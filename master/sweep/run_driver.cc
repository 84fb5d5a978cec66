// A run: NEAT plus the ribbon domain's bookkeeping.
#include "master/sweep/run_driver.h"

#include <algorithm>

#include "common/proto/convert.h"
#include "common/ribbon/seed_genome.h"
#include "master/neat/neat_proto.h"
#include "master/sweep/assess_outcome.h"

namespace ribo {

namespace pb = ::ribo::v1;

RunDriver::RunDriver(Neat neat, const TreatmentPlan& treatment, std::uint32_t generations,
                     std::uint64_t seed)
    : neat_(std::move(neat)),
      layout_(treatment.layout),
      folding_(treatment.folding),
      generations_(generations),
      seed_(seed) {
  BeginGeneration();
}

Result<RunDriver> RunDriver::Start(const TreatmentPlan& treatment, std::uint32_t generations,
                                   std::uint64_t seed) {
  const Genome seed_genome =
      RibbonSeedGenome(treatment.layout.variable.has_value(), 0.0, treatment.controller);
  Result<Neat> neat = Neat::Start(treatment.neat, seed_genome, seed);
  if (!neat) return neat.failure();
  return RunDriver(std::move(neat).value(), treatment, generations, seed);
}

Result<RunDriver> RunDriver::Restore(const TreatmentPlan& treatment, std::uint32_t generations,
                                     const pb::RunCheckpoint& checkpoint) {
  Result<Neat> neat = RestoreRun(checkpoint.neat());
  if (!neat) return neat.failure();
  if (!(neat->config() == treatment.neat)) {
    return Error{"the checkpoint's NEAT settings differ from the sweep file's"};
  }
  RunDriver driver(std::move(neat).value(), treatment, generations, checkpoint.seed());
  driver.records_.assign(checkpoint.generations().begin(), checkpoint.generations().end());
  // By the generations done, not the checkpoint's flag: a sweep extended to more generations
  // (`resume --generations`) continues its finished runs.
  driver.finished_ = driver.records_.size() >= generations;
  if (checkpoint.has_best_genome()) {
    Result<Genome> best = GenomeFromProto(checkpoint.best_genome());
    if (!best) return best.failure().Within("best_genome: ");
    driver.best_ = std::move(best).value();
    driver.best_fitness_ = checkpoint.best_fitness();
    driver.best_outcome_ = JobOutcome{pb::OK, checkpoint.best_fitness(), checkpoint.best_segments(),
                                      checkpoint.best_motors(), checkpoint.best_fold_pattern()};
  }
  // Outcomes reported before the checkpoint are in the NEAT state; only their ribbon details
  // are lost, and a checkpoint is taken only between generations, when there are none.
  return driver;
}

void RunDriver::BeginGeneration() {
  outcomes_.assign(neat_.state().population.size(), std::nullopt);
  handed_out_ = false;
}

std::vector<Job> RunDriver::TakeJobs() {
  if (finished_ || handed_out_) return {};
  handed_out_ = true;
  return neat_.PendingJobs();
}

Result<bool> RunDriver::Report(const JobKey& key, const JobOutcome& outcome) {
  if (finished_ || key.generation != neat_.generation() || key.individual >= outcomes_.size() ||
      outcomes_[key.individual].has_value()) {
    return false;
  }
  Result<ReportOutcome> reported =
      neat_.Report(key, AssessOutcome(outcome, layout_, folding_, neat_.config()));
  if (!reported) return reported.failure();
  outcomes_[key.individual] = outcome;
  if (!neat_.Complete()) return false;
  if (Status completed = CompleteGeneration(); !completed) return completed.failure();
  return true;
}

std::vector<Job> RunDriver::Retract(const std::vector<std::uint32_t>& individuals) {
  std::vector<Job> jobs;
  if (finished_) return jobs;
  for (const std::uint32_t i : individuals) {
    if (i >= outcomes_.size() || !outcomes_[i].has_value()) continue;
    const JobKey key{neat_.generation(), i};
    if (!neat_.Retract(key)) continue;
    outcomes_[i].reset();
    jobs.push_back({key, &neat_.state().population[i].genome});
  }
  return jobs;
}

Status RunDriver::CompleteGeneration() {
  // Find the generation's best robot before breeding replaces the population.
  std::size_t champion = 0;
  for (std::size_t i = 1; i < outcomes_.size(); ++i) {
    if (outcomes_[i]->fitness > outcomes_[champion]->fitness) champion = i;
  }
  const Genome champion_genome = neat_.state().population[champion].genome;
  const auto collided =
      static_cast<double>(std::count_if(outcomes_.begin(), outcomes_.end(), [](const auto& o) {
        return o->status == pb::FOLD_COLLISION;
      }));

  Result<GenerationStats> stats = neat_.Advance();
  if (!stats) return stats.failure();
  pb::GenerationRecord record;
  record.set_generation(stats->generation);
  record.set_evaluations(stats->evaluations);
  record.set_best_fitness(stats->best_fitness);
  record.set_mean_fitness(stats->mean_fitness);
  record.set_species(stats->species);
  record.set_fold_collision_share(collided / static_cast<double>(outcomes_.size()));
  record.set_best_hidden_nodes(stats->champion_hidden_nodes);
  record.set_best_connections(stats->champion_enabled_connections);
  record.set_best_segments(outcomes_[champion]->segments);
  if (stats->archive_size != 0) record.set_archive_size(stats->archive_size);
  if (neat_.config().search == SearchMode::kMapElites) {
    record.set_coverage(stats->coverage);
    record.set_qd_score(stats->qd_score);
  }
  records_.push_back(record);

  if (!best_ || outcomes_[champion]->fitness > best_fitness_) {
    best_ = champion_genome;
    best_fitness_ = outcomes_[champion]->fitness;
    best_outcome_ = *outcomes_[champion];
  }
  finished_ = records_.size() >= generations_;
  BeginGeneration();
  return Status::Ok();
}

void RunDriver::Checkpoint(const std::string& treatment, std::uint32_t run,
                           pb::RunCheckpoint* out) const {
  pb::RunCheckpoint& checkpoint = *out;
  checkpoint.Clear();
  checkpoint.set_treatment(treatment);
  checkpoint.set_run(run);
  checkpoint.set_seed(seed_);
  SaveRun(neat_, checkpoint.mutable_neat());
  for (const auto& record : records_) *checkpoint.add_generations() = record;
  checkpoint.set_finished(finished_);
  if (best_) {
    GenomeToProto(*best_, checkpoint.mutable_best_genome());
    checkpoint.set_best_fitness(best_fitness_);
    checkpoint.set_best_segments(best_outcome_.segments);
    checkpoint.set_best_motors(best_outcome_.motors);
    checkpoint.set_best_fold_pattern(best_outcome_.fold_pattern);
  }
}

}  // namespace ribo
