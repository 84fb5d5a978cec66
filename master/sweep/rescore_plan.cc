// The physics checks' jobs and rows.
#include "master/sweep/rescore_plan.h"

#include <cmath>
#include <cstdio>

#include "common/proto/convert.h"
#include "common/ribbon/fold_collision.h"
#include "common/ribbon/geometry.h"
#include "common/util/number_text.h"
#include "master/sweep/cache_key.h"
#include "master/sweep/result_check.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;

// The robot of one run's best genome under `treatment` with `simulation` (its folding may
// differ from the treatment's): its pattern, and the pairs that start inside each other.
struct DecodedBest {
  std::string pattern;
  std::uint32_t start_overlaps = 0;
};

Result<DecodedBest> DecodeBest(const pb::Genome& message, const TreatmentPlan& treatment,
                               const pb::SimulationSpec& simulation) {
  Result<Genome> genome = GenomeFromProto(message);
  if (!genome) return genome.failure();
  Result<FoldingConfig> folding = FoldingFromProto(simulation);
  if (!folding) return folding.failure();
  TreatmentPlan as_asked = treatment;
  as_asked.folding = *folding;
  Result<std::string> key = CacheKeyOfGenome(*genome, as_asked);
  if (!key) return key.failure();
  DecodedBest best;
  best.pattern = PatternOfKey(*key);
  Result<FoldPattern> pattern = ParseFoldPattern(best.pattern, treatment.layout.motor_spacing);
  if (!pattern) return pattern.failure();
  const FoldedRibbon ribbon = FoldRibbon(*pattern, treatment.layout.motor_spacing, *folding);
  best.start_overlaps = OverlappingSegmentPairs(ribbon, folding->overlap_tolerance_m);
  return best;
}

}  // namespace

Result<std::vector<RescoreJob>> PlanRescore(
    const SweepPlan& plan, const std::map<std::uint32_t, pb::RunCheckpoint>& checkpoints,
    const RescoreOptions& options) {
  if (options.seeds > kMaxRescoreSeeds) {
    return Error{"--seeds " + std::to_string(options.seeds) + ": at most " +
                 std::to_string(kMaxRescoreSeeds)};
  }
  std::vector<RescoreJob> jobs;
  for (std::uint32_t index = 0; index < plan.runs.size(); ++index) {
    const auto found = checkpoints.find(index);
    if (found == checkpoints.end() || !found->second.has_best_genome()) continue;
    const pb::RunCheckpoint& checkpoint = found->second;
    const RunId& id = plan.runs[index];
    const TreatmentPlan& treatment = plan.treatments[id.treatment];
    pb::SimulationSpec simulation = treatment.simulation;
    simulation.MergeFrom(options.settings);
    if (Result<PhysicsConfig> physics = PhysicsFromProto(simulation); !physics) {
      return physics.failure().Within("treatment " + treatment.name + ": ");
    }
    Result<DecodedBest> best = DecodeBest(checkpoint.best_genome(), treatment, simulation);
    if (!best) {
      return best.failure().Within(RunName(plan, id) + ": its best genome: ");
    }
    const auto add = [&](std::string check, const pb::SimulationSpec& spec) {
      RescoreJob job;
      job.treatment = id.treatment;
      job.run = id.run;
      job.check = std::move(check);
      job.ode_seed = spec.ode_seed();
      job.generations = static_cast<std::uint32_t>(checkpoint.generations_size());
      job.finished = checkpoint.finished();
      job.pattern = best->pattern;
      job.layout = treatment.layout;
      job.instability_limit_m = spec.instability_limit_m();
      job.start_overlaps = best->start_overlaps;
      job.job.mutable_key()->set_run(static_cast<std::uint32_t>(jobs.size()));
      job.job.mutable_key()->set_generation(0);
      job.job.mutable_key()->set_individual(0);
      *job.job.mutable_genome() = checkpoint.best_genome();
      *job.job.mutable_ribbon() = treatment.ribbon;
      *job.job.mutable_simulation() = spec;
      jobs.push_back(std::move(job));
    };
    add("as-evolved", simulation);
    pb::SimulationSpec held = simulation;
    held.set_amplitude_rad(0.0);
    add("motors-held", held);
    for (std::uint32_t s = 1; s <= options.seeds; ++s) {
      pb::SimulationSpec reseeded = simulation;
      reseeded.set_ode_seed(simulation.ode_seed() + s);
      add("seed-" + std::to_string(s), reseeded);
    }
  }
  return jobs;
}

std::string RescoreFault(const RescoreJob& job, const pb::EvaluationResult& result) {
  const Status plausible =
      ImplausibleResult(result, job.layout, job.instability_limit_m, job.pattern);
  return plausible ? std::string() : plausible.error();
}

std::string RescoreCsv(const SweepPlan& plan, const std::vector<RescoreJob>& jobs,
                       const std::vector<pb::EvaluationResult>& results) {
  std::string csv =
      "treatment,run,check,ode_seed,generations,finished,status,fitness,travel_m,"
      "start_overlaps,segments,motors\n";
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const RescoreJob& job = jobs[i];
    const pb::EvaluationResult& r = results[i];
    const double travel = std::hypot(r.end_center_of_mass().x() - r.start_center_of_mass().x(),
                                     r.end_center_of_mass().y() - r.start_center_of_mass().y());
    csv += plan.treatments[job.treatment].name + "," + std::to_string(job.run) + "," + job.check +
           "," + std::to_string(job.ode_seed) + "," + std::to_string(job.generations) + "," +
           (job.finished ? "1" : "0") + "," + pb::EvaluationStatus_Name(r.status()) + "," +
           RoundTrip(r.fitness()) + "," + RoundTrip(r.status() == pb::OK ? travel : 0.0) + "," +
           std::to_string(job.start_overlaps) + "," + std::to_string(r.segments()) + "," +
           std::to_string(r.motors()) + "\n";
  }
  return csv;
}

}  // namespace ribo
