// The physics checks' jobs: every run's best robot as evolved, held and reseeded, keyed by
// index; and the one plausibility rule judging the workers' answers to them.
#include "master/sweep/rescore_plan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/proto/convert.h"
#include "common/ribbon/seed_genome.h"
#include "worker/job/evaluate_job.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using ::testing::HasSubstr;

constexpr char kSweep[] = R"(name: "s"
generations: 3
runs_per_treatment: 2
treatment { name: "a" ribbon { segments: 60 motor_spacing: 30 } simulation { ode_seed: 10 } }
)";

class RescorePlanTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto plan = ParseSweep(kSweep, "s.txtpb");
    ASSERT_TRUE(plan.ok()) << plan.error();
    plan_ = *plan;
    // Run 1 has a best genome; run 0 has not started a generation.
    pb::RunCheckpoint& c = checkpoints_[1];
    c.set_run(1);
    c.add_generations()->set_generation(0);
    *c.mutable_best_genome() = GenomeToProto(RibbonSeedGenome(false, 1.0));
  }

  SweepPlan plan_;
  std::map<std::uint32_t, pb::RunCheckpoint> checkpoints_;
};

TEST_F(RescorePlanTest, EachRunWithABestRobotGetsItsChecksKeyedByIndex) {
  RescoreOptions options;
  options.seeds = 2;
  const Result<std::vector<RescoreJob>> jobs = PlanRescore(plan_, checkpoints_, options);
  ASSERT_TRUE(jobs.ok()) << jobs.error();
  ASSERT_EQ(jobs->size(), 4u);
  EXPECT_EQ((*jobs)[0].check, "as-evolved");
  EXPECT_EQ((*jobs)[1].check, "motors-held");
  EXPECT_EQ((*jobs)[1].job.simulation().amplitude_rad(), 0.0);
  EXPECT_EQ((*jobs)[2].ode_seed, 11u);  // The treatment's seed plus one.
  EXPECT_EQ((*jobs)[3].ode_seed, 12u);
  for (std::uint32_t i = 0; i < jobs->size(); ++i) {
    EXPECT_EQ((*jobs)[i].job.key().run(), i);
    EXPECT_EQ((*jobs)[i].run, 1u);
    EXPECT_EQ((*jobs)[i].generations, 1u);
  }
}

TEST_F(RescorePlanTest, SettingsReplaceTheTreatmentsAndBadOnesAreRefused) {
  RescoreOptions options;
  options.settings.set_part_contacts(pb::OVERLAPS_UNPUSHED);
  Result<std::vector<RescoreJob>> jobs = PlanRescore(plan_, checkpoints_, options);
  ASSERT_TRUE(jobs.ok()) << jobs.error();
  EXPECT_EQ((*jobs)[0].job.simulation().part_contacts(), pb::OVERLAPS_UNPUSHED);
  EXPECT_EQ((*jobs)[0].job.simulation().ode_seed(), 10u);  // Kept where not replaced.
  options.settings.set_erp(3.0);
  jobs = PlanRescore(plan_, checkpoints_, options);
  ASSERT_FALSE(jobs.ok());
  EXPECT_THAT(jobs.error(), HasSubstr("erp"));
}

TEST_F(RescorePlanTest, AnAnswerIsJudgedByTheRuleOfASweepsAnswers) {
  const Result<std::vector<RescoreJob>> jobs = PlanRescore(plan_, checkpoints_, {});
  ASSERT_TRUE(jobs.ok()) << jobs.error();
  const RescoreJob& job = (*jobs)[0];
  const pb::EvaluationResult honest = EvaluateJob(job.job);  // As a worker computes it.
  ASSERT_EQ(honest.fold_pattern(), job.pattern);
  EXPECT_EQ(RescoreFault(job, honest), "");
  pb::EvaluationResult boastful = honest;
  boastful.set_fitness(1e9);
  EXPECT_THAT(RescoreFault(job, boastful), HasSubstr("impossible"));
  pb::EvaluationResult other = honest;
  other.set_fold_pattern(std::string(59, '.') + "U");
  EXPECT_THAT(RescoreFault(job, other), HasSubstr("fold pattern"));
  pb::EvaluationResult longer = honest;
  longer.set_segments(90);
  EXPECT_THAT(RescoreFault(job, longer), HasSubstr("segments"));
}

}  // namespace
}  // namespace ribo
