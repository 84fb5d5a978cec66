// The end-of-sweep lines: each treatment's final best over runs, and why runs ended at 0.
#include "master/sweep/sweep_summary.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

constexpr char kSweep[] = R"(name: "s"
generations: 2
runs_per_treatment: 2
treatment { name: "walks" ribbon { segments: 60 motor_spacing: 30 } }
treatment { name: "rejected" ribbon { segments: 150 motor_spacing: 10 } }
treatment { name: "mixed" ribbon { segments: 60 motor_spacing: 10 } }
treatment { name: "waiting" ribbon { segments: 60 motor_spacing: 15 } }
)";

// A run of two generations with these best fitnesses and fold-collision shares.
pb::RunCheckpoint TwoGenerations(double best0, double share0, double best1, double share1) {
  pb::RunCheckpoint run;
  pb::GenerationRecord* g = run.add_generations();
  g->set_best_fitness(best0);
  g->set_fold_collision_share(share0);
  g = run.add_generations();
  g->set_best_fitness(best1);
  g->set_fold_collision_share(share1);
  run.set_best_fitness(std::max(best0, best1));  // As the run's driver records it.
  return run;
}

TEST(SummaryLines, EachTreatmentsBestAndWhyItsRunsEndedAtZero) {
  Result<SweepPlan> plan = ParseSweep(kSweep, "s.txtpb");
  ASSERT_TRUE(plan.ok()) << plan.error();
  const std::map<std::uint32_t, pb::RunCheckpoint> checkpoints = {
      {0, TwoGenerations(3.0, 0.5, 2.0, 0.4)},  // walks: final best 3 and 5.
      {1, TwoGenerations(1.0, 0.5, 5.0, 0.4)},
      {2, TwoGenerations(0.0, 1.0, 0.0, 1.0)},  // rejected: every robot of both, in both runs.
      {3, TwoGenerations(0.0, 1.0, 0.0, 1.0)},
      {4, TwoGenerations(0.0, 1.0, 0.0, 0.9)},  // mixed: robots let through, none above 0.
      {5, TwoGenerations(4.0, 0.8, 4.0, 0.8)},
  };
  const std::vector<std::string> lines = SummaryLines(*plan, checkpoints);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "walks: final best 4.00 m (sd 1.41) over 2 runs");
  EXPECT_EQ(lines[1],
            "rejected: final best 0.00 m (sd 0.00) over 2 runs; every run ended at 0: 2 runs "
            "found no robot the fold check lets through (parts two motors apart overlap, "
            "docs/model.md \"Collisions\")");
  EXPECT_THAT(lines[2], HasSubstr("final best 2.00 m (sd 2.83) over 2 runs; 1 run ended at 0: "
                                  "1 run had robots the fold check let through, but none scored "
                                  "above 0"));
  EXPECT_EQ(lines[3], "waiting: no run started");
}

}  // namespace
}  // namespace ribo
