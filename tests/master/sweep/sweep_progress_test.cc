// A sweep's progress from its checkpoints: runs started and finished, run-generations, the total.
#include "master/sweep/sweep_progress.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace ribo {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
namespace pb = ::ribo::v1;

constexpr char kSweep[] = R"(name: "p"
generations: 4
runs_per_treatment: 2
treatment { name: "a" ribbon { segments: 60 motor_spacing: 10 } }
treatment { name: "longer-name" ribbon { segments: 60 motor_spacing: 30 } runs: 3 }
)";

}  // namespace

void PrintTo(const TreatmentProgress& t, std::ostream* os) {
  *os << t.name << ": runs " << t.runs << ", started " << t.runs_started << ", finished "
      << t.runs_finished << ", " << t.run_generations_done << " / " << t.run_generations;
}

namespace {

pb::RunCheckpoint WithGenerations(int generations) {
  pb::RunCheckpoint checkpoint;
  for (int g = 0; g < generations; ++g) checkpoint.add_generations()->set_generation(g);
  return checkpoint;
}

TEST(SweepProgress, CountsRunsAndRunGenerationsPerTreatment) {
  Result<SweepPlan> plan = ParseSweep(kSweep, "p.txtpb");
  ASSERT_TRUE(plan.ok()) << plan.error();
  // Runs 0-1 are a's, 2-4 longer-name's.
  const std::map<std::uint32_t, pb::RunCheckpoint> checkpoints = {{0, WithGenerations(4)},
                                                                  {1, WithGenerations(1)},
                                                                  {3, WithGenerations(4)},
                                                                  {4, WithGenerations(0)}};
  EXPECT_THAT(SweepProgress(*plan, checkpoints),
              ElementsAre(TreatmentProgress{"a", 2, 2, 1, 5, 8},
                          TreatmentProgress{"longer-name", 3, 2, 1, 4, 12},
                          TreatmentProgress{"all", 5, 4, 2, 9, 20}));
}

TEST(SweepProgress, CountsNoMoreThanThePlanHas) {
  Result<SweepPlan> plan = ParseSweep(kSweep, "p.txtpb");
  ASSERT_TRUE(plan.ok()) << plan.error();
  // A checkpoint past the plan's generations, and one of a run the plan does not have.
  const std::map<std::uint32_t, pb::RunCheckpoint> checkpoints = {{0, WithGenerations(9)},
                                                                  {5, WithGenerations(4)}};
  EXPECT_THAT(SweepProgress(*plan, checkpoints),
              ElementsAre(TreatmentProgress{"a", 2, 1, 1, 4, 8},
                          TreatmentProgress{"longer-name", 3, 0, 0, 0, 12},
                          TreatmentProgress{"all", 5, 1, 1, 4, 20}));
}

TEST(SweepProgress, TheTableHasARowATreatmentAndTheTotal) {
  Result<SweepPlan> plan = ParseSweep(kSweep, "p.txtpb");
  ASSERT_TRUE(plan.ok()) << plan.error();
  const std::string table = ProgressTable(SweepProgress(*plan, {{0, WithGenerations(2)}}));
  EXPECT_THAT(table, HasSubstr("treatment"));
  EXPECT_THAT(table, HasSubstr("run-generations"));
  EXPECT_THAT(table, ::testing::ContainsRegex("a +2 +1 +0 +2 / 8 +25.0%"));
  EXPECT_THAT(table, ::testing::ContainsRegex("longer-name +3 +0 +0 +0 / 12 +0.0%"));
  EXPECT_THAT(table, ::testing::ContainsRegex("all +5 +1 +0 +2 / 20 +10.0%"));
}

}  // namespace
}  // namespace ribo
