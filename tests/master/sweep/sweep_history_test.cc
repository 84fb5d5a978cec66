// The history the dashboard draws: best so far a run, summarised a treatment and a generation
// over the runs that reached it; a generation seen again counts once; the plan bounds it all.
#include "master/sweep/sweep_history.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/proto/message_io.h"

namespace ribo {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Pair;
namespace pb = ::ribo::v1;

constexpr char kSweep[] = R"(name: "h"
generations: 3
runs_per_treatment: 2
treatment { name: "a" ribbon { segments: 60 motor_spacing: 10 } }
treatment { name: "b" ribbon { segments: 60 motor_spacing: 30 } }
)";

pb::RunCheckpoint WithBest(std::initializer_list<double> best) {
  pb::RunCheckpoint checkpoint;
  int g = 0;
  for (const double fitness : best) {
    pb::GenerationRecord* record = checkpoint.add_generations();
    record->set_generation(g++);
    record->set_best_fitness(fitness);
  }
  return checkpoint;
}

TEST(SweepHistory, SummarisesBestSoFarOverTheRunsThatReachedEachGeneration) {
  Result<SweepPlan> plan = ParseSweep(kSweep, "h.txtpb");
  ASSERT_TRUE(plan.ok()) << plan.error();
  // Runs 0-1 are a's, 2-3 b's. Run 0's second generation is worse than its first: the curve
  // keeps the best so far.
  SweepHistory history(*plan, {{0, WithBest({4.0, 2.0, 6.0})}, {1, WithBest({1.0})}});
  SweepHistory::Live now;
  now.epoch = 2;
  now.progress.runs_total = 4;
  now.progress.runs_done = 1;
  now.workers = 3;
  const pb::LiveView view = history.View(now);
  EXPECT_EQ(view.sweep(), "h");
  EXPECT_EQ(view.epoch(), 2U);
  EXPECT_EQ(view.generations(), 3U);
  EXPECT_EQ(view.workers(), 3U);
  EXPECT_FALSE(view.done());
  ASSERT_EQ(view.treatments_size(), 2);
  const pb::LiveTreatment& a = view.treatments(0);
  EXPECT_EQ(a.name(), "a");
  EXPECT_EQ(a.runs(), 2U);
  EXPECT_EQ(a.runs_started(), 2U);
  EXPECT_EQ(a.runs_done(), 1U);
  EXPECT_EQ(a.best_fitness(), 6.0);
  ASSERT_EQ(a.curve_size(), 3);
  EXPECT_EQ(a.curve(0).runs(), 2U);
  EXPECT_EQ(a.curve(0).mean(), 2.5);
  EXPECT_EQ(a.curve(0).min(), 1.0);
  EXPECT_EQ(a.curve(0).max(), 4.0);
  EXPECT_EQ(a.curve(1).generation(), 1U);
  EXPECT_EQ(a.curve(1).runs(), 1U);
  EXPECT_EQ(a.curve(1).mean(), 4.0);  // Best so far, not the generation's 2.
  EXPECT_EQ(a.curve(2).mean(), 6.0);
  const pb::LiveTreatment& b = view.treatments(1);
  EXPECT_EQ(b.runs_started(), 0U);
  EXPECT_FALSE(b.has_best_fitness());
  EXPECT_EQ(b.curve_size(), 0);
  EXPECT_THAT(history.BestByTreatment(), ElementsAre(Pair("a", 6.0)));
}

TEST(SweepHistory, AGenerationSeenAgainCountsOnceAndThePlanBoundsTheRuns) {
  Result<SweepPlan> plan = ParseSweep(kSweep, "h.txtpb");
  ASSERT_TRUE(plan.ok()) << plan.error();
  // A run the plan lacks, and one with more generations than the plan's.
  SweepHistory history(*plan, {{9, WithBest({50.0})}, {2, WithBest({1.0, 2.0, 3.0, 40.0})}});
  history.See(3, WithBest({5.0}));
  history.See(3, WithBest({5.0}));  // The same checkpoint again: a resent generation.
  history.See(3, WithBest({5.0, 7.0}));
  const pb::LiveView view = history.View({});
  ASSERT_EQ(view.treatments_size(), 2);
  const pb::LiveTreatment& b = view.treatments(1);
  EXPECT_EQ(b.runs_started(), 2U);
  EXPECT_EQ(b.runs_done(), 1U);
  EXPECT_EQ(b.best_fitness(), 7.0);
  ASSERT_EQ(b.curve_size(), 3);
  EXPECT_EQ(b.curve(0).runs(), 2U);
  EXPECT_EQ(b.curve(0).mean(), 3.0);
  EXPECT_EQ(b.curve(1).mean(), 4.5);
  EXPECT_EQ(b.curve(2).runs(), 1U);
  EXPECT_EQ(b.curve(2).mean(), 3.0);
  EXPECT_THAT(history.BestByTreatment(), ElementsAre(Pair("b", 7.0)));
}

TEST(SweepHistory, TheViewsJsonHasTheSchemasFieldNames) {
  Result<SweepPlan> plan = ParseSweep(kSweep, "h.txtpb");
  ASSERT_TRUE(plan.ok()) << plan.error();
  SweepHistory history(*plan, {{0, WithBest({4.0})}});
  SweepHistory::Live now;
  now.progress.generations_done = 1;
  now.progress.generations_total = 12;
  const std::string json = ToJsonLine(history.View(now));
  EXPECT_THAT(json, HasSubstr("\"run_generations_done\":1,\"run_generations\":12"));
  EXPECT_THAT(json, HasSubstr("\"curve\":[{\"generation\":0,\"runs\":1,\"mean\":4,"));
}

}  // namespace
}  // namespace ribo
