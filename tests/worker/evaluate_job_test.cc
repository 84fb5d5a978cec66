// The job seam: job messages in, result messages that name the job out.
#include "worker/job/evaluate_job.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/proto/convert.h"
#include "common/ribbon/seed_genome.h"

namespace ribo {

namespace pb = ::ribo::v1;
namespace {

using ::testing::HasSubstr;

pb::EvaluationJob PatternJob(const std::string& pattern, std::uint32_t spacing) {
  pb::EvaluationJob job;
  job.set_sweep_id("sweep-a");
  job.set_epoch(3);
  job.mutable_key()->set_run(2);
  job.mutable_key()->set_generation(5);
  job.mutable_key()->set_individual(17);
  job.set_attempt(1);
  job.set_fold_pattern(pattern);
  job.mutable_ribbon()->set_segments(static_cast<std::uint32_t>(pattern.size()));
  job.mutable_ribbon()->set_motor_spacing(spacing);
  job.mutable_simulation()->set_steps(50);
  return job;
}

TEST(EvaluateJob, ResultNamesTheJob) {
  const pb::EvaluationResult result = EvaluateJob(PatternJob(std::string(60, '.'), 30));
  EXPECT_EQ(result.status(), pb::OK) << result.reason();
  EXPECT_EQ(result.sweep_id(), "sweep-a");
  EXPECT_EQ(result.epoch(), 3u);
  EXPECT_EQ(result.key().individual(), 17u);
  EXPECT_EQ(result.key().generation(), 5u);
  EXPECT_EQ(result.attempt(), 1u);
  EXPECT_EQ(result.segments(), 60u);
  EXPECT_EQ(result.motors(), 1u);
  EXPECT_EQ(result.steps_simulated(), 50u);
  EXPECT_EQ(result.fold_pattern(), std::string(60, '.'));
  EXPECT_GT(result.compute_time_s(), 0.0);
}

TEST(EvaluateJob, IdenticalJobsGiveIdenticalResultsButForTheTime) {
  pb::EvaluationResult a = EvaluateJob(PatternJob(std::string(60, '.'), 10));
  pb::EvaluationResult b = EvaluateJob(PatternJob(std::string(60, '.'), 10));
  // Simulated, not two refusals that agree.
  ASSERT_EQ(a.status(), pb::OK) << a.reason();
  EXPECT_EQ(a.steps_simulated(), b.steps_simulated());
  EXPECT_GT(a.steps_simulated(), 0u);
  a.clear_compute_time_s();
  b.clear_compute_time_s();
  EXPECT_EQ(a.SerializeAsString(), b.SerializeAsString());
}

// Tells the simulation to stop once `stop` is set.
class Stopper : public PhaseObserver {
 public:
  PhaseVerdict Enter(SimulationPhase /*phase*/) override {
    return stop ? PhaseVerdict::kStop : PhaseVerdict::kGoOn;
  }
  bool stop = false;
};

TEST(EvaluateJob, AJobThatRunsToTheEndGivesTheSameResultWhenItCouldHaveBeenStopped) {
  const pb::EvaluationJob job = PatternJob(std::string(60, '.'), 10);
  Stopper going_on;
  std::optional<pb::EvaluationResult> watched = EvaluateJobUnlessStopped(job, going_on);
  ASSERT_TRUE(watched.has_value());
  pb::EvaluationResult plain = EvaluateJob(job);
  watched->clear_compute_time_s();
  plain.clear_compute_time_s();
  EXPECT_EQ(watched->SerializeAsString(), plain.SerializeAsString());
}

TEST(EvaluateJob, AStoppedJobGivesNoResult) {
  Stopper stopper;
  stopper.stop = true;
  EXPECT_FALSE(EvaluateJobUnlessStopped(PatternJob(std::string(60, '.'), 10), stopper));
  // Invalid input is not simulated: its result comes back, stopped or not.
  pb::EvaluationJob invalid = PatternJob(std::string(60, '.'), 10);
  invalid.clear_fold_pattern();
  const std::optional<pb::EvaluationResult> refused = EvaluateJobUnlessStopped(invalid, stopper);
  ASSERT_TRUE(refused.has_value());
  EXPECT_EQ(refused->status(), pb::INVALID_INPUT);
}

TEST(EvaluateJob, GenomeJobsAreDecoded) {
  pb::EvaluationJob job = PatternJob(std::string(30, '.'), 10);
  *job.mutable_genome() = GenomeToProto(RibbonSeedGenome(false, 0.0));
  const pb::EvaluationResult result = EvaluateJob(job);
  EXPECT_EQ(result.status(), pb::OK) << result.reason();
  EXPECT_EQ(result.fold_pattern(), std::string(30, '.'));
}

TEST(EvaluateJob, BadJobsAreInvalidInputWithReason) {
  pb::EvaluationJob job = PatternJob(std::string(60, '.'), 30);
  job.clear_fold_pattern();
  EXPECT_THAT(EvaluateJob(job).reason(), HasSubstr("neither a genome nor a fold pattern"));

  job = PatternJob("..........L.........", 10);
  pb::EvaluationResult result = EvaluateJob(job);
  EXPECT_EQ(result.status(), pb::INVALID_INPUT);
  EXPECT_THAT(result.reason(), HasSubstr("position 10"));

  job = PatternJob(std::string(60, '.'), 30);
  job.mutable_simulation()->set_erp(2.0);
  EXPECT_THAT(EvaluateJob(job).reason(), HasSubstr("simulation.erp"));

  job = PatternJob(std::string(60, '.'), 30);
  job.mutable_ribbon()->set_collision_mode(pb::COLLISION_MODE_UNSPECIFIED);
  EXPECT_THAT(EvaluateJob(job).reason(), HasSubstr("collision_mode"));
}

TEST(EvaluateJob, AJobWithAFieldThisBuildDoesNotKnowIsInvalidInputNamingIt) {
  // As a master of a newer model would send it: its simulation has a field 999 this worker
  // would otherwise ignore, evaluating the job under its own model.
  pb::EvaluationJob job = PatternJob(std::string(60, '.'), 30);
  pb::EvaluationResult known = EvaluateJob(job);
  ASSERT_EQ(known.status(), pb::OK) << known.reason();
  std::string bytes = job.SerializeAsString();
  pb::SimulationSpec newer = job.simulation();
  newer.GetReflection()->MutableUnknownFields(&newer)->AddVarint(999, 1);
  pb::EvaluationJob with_simulation;
  *with_simulation.mutable_simulation() = newer;
  bytes += with_simulation.SerializeAsString();  // Merged on parse, as the master's bytes are.
  pb::EvaluationJob parsed;
  ASSERT_TRUE(parsed.ParseFromString(bytes));
  const pb::EvaluationResult result = EvaluateJob(parsed);
  EXPECT_EQ(result.status(), pb::INVALID_INPUT);
  EXPECT_THAT(result.reason(), HasSubstr("field 999 of ribo.v1.SimulationSpec"));
  EXPECT_THAT(result.reason(), HasSubstr("another model"));

  // Deeper: a connection gene of the genome.
  pb::EvaluationJob genome_job = PatternJob(std::string(60, '.'), 30);
  pb::ConnectionGene* gene = genome_job.mutable_genome()->add_connections();
  gene->GetReflection()->MutableUnknownFields(gene)->AddFixed32(77, 5);
  pb::EvaluationJob reparsed;
  ASSERT_TRUE(reparsed.ParseFromString(genome_job.SerializeAsString()));
  EXPECT_THAT(EvaluateJob(reparsed).reason(), HasSubstr("field 77 of ribo.v1.ConnectionGene"));
}

TEST(EvaluateJob, OutputSigmoidSlopeComesFromTheJob) {
  pb::EvaluationJob job = PatternJob(std::string(30, '.'), 10);
  Genome genome = RibbonSeedGenome(false, 0.0);
  genome.connections[1].weight = 0.1;  // bias -> ud: 0.240 at slope 4.9, 0.462 at slope 10.
  *job.mutable_genome() = GenomeToProto(genome);
  job.mutable_ribbon()->set_collision_mode(pb::COLLISIONS_OFF);  // Up everywhere curls over.
  EXPECT_EQ(EvaluateJob(job).fold_pattern(), std::string(30, '.'));
  job.mutable_simulation()->set_output_sigmoid_slope(10.0);
  const pb::EvaluationResult result = EvaluateJob(job);
  EXPECT_EQ(result.status(), pb::OK) << result.reason();
  EXPECT_EQ(result.fold_pattern(), ".UUUUUUUUU.UUUUUUUUU.UUUUUUUUU");
  job.mutable_simulation()->set_output_sigmoid_slope(-1.0);
  EXPECT_THAT(EvaluateJob(job).reason(), HasSubstr("simulation.output_sigmoid_slope must be > 0"));
}

TEST(EvaluateJob, OutputThatIsNotABipolarSigmoidIsInvalidInput) {
  pb::EvaluationJob job = PatternJob(std::string(30, '.'), 10);
  *job.mutable_genome() = GenomeToProto(RibbonSeedGenome(false, 0.0));
  job.mutable_genome()->set_id(12);
  job.mutable_genome()->mutable_nodes(4)->set_activation(pb::SIGMOID);  // Node 4: lr.
  const pb::EvaluationResult result = EvaluateJob(job);
  EXPECT_EQ(result.status(), pb::INVALID_INPUT);
  EXPECT_EQ(result.reason(),
            "genome 12: node gene 4 (output lr) has activation SIGMOID; outputs use "
            "BIPOLAR_SIGMOID");
}

TEST(EvaluateJob, RibbonAboveTheLengthLimitIsInvalidInput) {
  pb::EvaluationJob job = PatternJob(std::string(30, '.'), 10);
  *job.mutable_genome() = GenomeToProto(RibbonSeedGenome(false, 0.0));
  job.mutable_ribbon()->set_segments(4294967280u);  // A multiple of 10; only the limit stops it.
  const pb::EvaluationResult result = EvaluateJob(job);
  EXPECT_EQ(result.status(), pb::INVALID_INPUT);
  EXPECT_THAT(result.reason(), HasSubstr("ribbon.segments 4294967280 exceeds the limit of 10000"));
  EXPECT_THAT(FoldJob(job).error(), HasSubstr("exceeds the limit of 10000"));

  *job.mutable_genome() = GenomeToProto(RibbonSeedGenome(true, 0.0));
  job.mutable_ribbon()->mutable_variable()->set_max_segments(10010);
  EXPECT_THAT(EvaluateJob(job).reason(),
              HasSubstr("ribbon.variable.max_segments 10010 exceeds the limit of 10000"));
}

TEST(EvaluateJob, SchemaDefaultsAreTheStructDefaults) {
  Result<PhysicsConfig> physics = PhysicsFromProto(pb::SimulationSpec());
  ASSERT_TRUE(physics.ok()) << physics.error();
  EXPECT_EQ(*physics, PhysicsConfig{});
  pb::SimulationSpec spec;
  PhysicsToProto(PhysicsConfig{}, &spec);
  EXPECT_EQ(spec.SerializeAsString().empty(), false);
  EXPECT_EQ(*PhysicsFromProto(spec), PhysicsConfig{});
}

}  // namespace
}  // namespace ribo
