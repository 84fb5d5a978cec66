// Rescore CSVs read into the report: summaries per treatment, each run's numbers, errors that
// name the line; and claims tested on re-scored robots instead of the recorded fitness.
#include "master/report/physics_checks.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "master/report/claims.h"
#include "master/report/report_data.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using ::testing::HasSubstr;

constexpr char kSweep[] = R"(name: "s"
generations: 2
runs_per_treatment: 2
treatment { name: "a" ribbon { segments: 60 motor_spacing: 30 } }
treatment { name: "b" ribbon { segments: 60 motor_spacing: 10 } }
)";

constexpr char kHeader[] =
    "treatment,run,check,ode_seed,generations,finished,status,fitness,travel_m,start_overlaps,"
    "segments,motors\n";

// Run r of treatment t: as evolved f, motors held travelling `held`, seeds 1 and 2 at f +- d.
std::string Rows(const std::string& t, int r, double f, double held, double d, int overlaps) {
  const std::string tail = "," + std::to_string(overlaps) + ",60,1\n";
  const std::string head = t + "," + std::to_string(r) + ",";
  return head + "as-evolved,0,2,1,OK," + std::to_string(f) + ",1" + tail + head +
         "motors-held,0,2,1,OK,0," + std::to_string(held) + tail + head + "seed-1,1,2,1,OK," +
         std::to_string(f + d) + ",1" + tail + head + "seed-2,2,2,1,OK," + std::to_string(f - d) +
         ",1" + tail;
}

pb::Report TwoByTwo() {
  const Result<SweepPlan> plan = ParseSweep(kSweep, "s.txtpb");
  EXPECT_TRUE(plan.ok()) << plan.error();
  std::map<std::uint32_t, pb::RunCheckpoint> checkpoints;
  for (std::uint32_t i = 0; i < 4; ++i) {
    pb::RunCheckpoint& c = checkpoints[i];
    c.set_run(i % 2);
    c.set_finished(true);
    for (std::uint32_t g = 0; g < 2; ++g) {
      pb::GenerationRecord* r = c.add_generations();
      r->set_generation(g);
      r->set_evaluations(10ULL * (g + 1));
      r->set_best_fitness(i < 2 ? 20.0 + i : 40.0 + i);  // Recorded: a (20, 21), b (42, 43).
      r->set_best_segments(60);
    }
    c.set_best_fitness(i < 2 ? 20.0 + i : 40.0 + i);
  }
  return BuildReport(*plan, checkpoints);
}

// a walks by the push: far with motors held, little without; b walks by its motors.
std::string Csv() {
  return std::string(kHeader) + Rows("a", 0, 30, 28, 3, 40) + Rows("a", 1, 32, 25, 1, 60) +
         Rows("b", 0, 20, 0.1, 2, 0) + Rows("b", 1, 22, 0.3, 0, 2);
}

// A report of two sweeps (their treatments renamed x/a, x/b and y/a, y/b): each sweep's rescore
// of one name fills one check, its rows read under the sweep's prefix.
TEST(PhysicsChecks, TheRescoresOfOneNameInSeveralSweepsAreOneCheck) {
  pb::Report report = TwoByTwo();
  pb::Report second = TwoByTwo();
  for (pb::TreatmentResult& t : *report.mutable_treatments()) t.set_name("x/" + t.name());
  for (pb::TreatmentResult& t : *second.mutable_treatments()) {
    t.set_name("y/" + t.name());
    *report.add_treatments() = t;
  }
  const std::string y =
      std::string(kHeader) + Rows("a", 0, 3, 0.2, 0, 0) + Rows("a", 1, 5, 0.4, 0, 0);
  ASSERT_TRUE(AddPhysicsCheck("model", Csv(), "x/model.csv", "", &report, "x/").ok());
  ASSERT_TRUE(AddPhysicsCheck("model", y, "y/model.csv", "", &report, "y/").ok());
  ASSERT_EQ(report.physics_checks_size(), 1);
  const pb::PhysicsCheck& check = report.physics_checks(0);
  ASSERT_EQ(check.treatments_size(), 3);
  EXPECT_EQ(check.treatments(0).treatment(), "x/a");
  EXPECT_EQ(check.treatments(1).treatment(), "x/b");
  EXPECT_EQ(check.treatments(2).treatment(), "y/a");
  EXPECT_DOUBLE_EQ(check.treatments(2).as_evolved().mean(), 4.0);
  EXPECT_DOUBLE_EQ(check.treatments(2).motors_held_travel().mean(), 0.3);
  // Another sweep's rescore of the same name with other settings is a conflict, not a merge.
  const Status other =
      AddPhysicsCheck("model", y, "z/model.csv", "simulation { x: 1 }\n", &report, "y/");
  ASSERT_FALSE(other.ok());
  EXPECT_THAT(other.error(), HasSubstr("z/model.csv: the rescore \"model\" of another sweep "
                                       "has other settings"));
  // A row of the other sweep's treatment is not this sweep's.
  EXPECT_FALSE(AddPhysicsCheck("held", y, "y/held.csv", "", &report, "z/").ok());
}

TEST(PhysicsChecks, EachTreatmentIsSummarisedOverItsRuns) {
  pb::Report report = TwoByTwo();
  ASSERT_TRUE(AddPhysicsCheck("model", Csv(), "model.csv", "", &report).ok());
  ASSERT_EQ(report.physics_checks_size(), 1);
  const pb::PhysicsCheck& check = report.physics_checks(0);
  EXPECT_EQ(check.seeds(), 2u);
  ASSERT_EQ(check.treatments_size(), 2);
  const pb::PhysicsCheckTreatment& a = check.treatments(0);
  EXPECT_EQ(a.treatment(), "a");
  EXPECT_EQ(a.runs(), 2u);
  EXPECT_DOUBLE_EQ(a.as_evolved().mean(), 31);
  EXPECT_DOUBLE_EQ(a.mean_over_seeds().mean(), 31);  // f, f + d, f - d.
  EXPECT_DOUBLE_EQ(a.sd_over_seeds().max(), 3);      // Run 0: sd of 30, 33, 27.
  EXPECT_DOUBLE_EQ(a.motors_held_travel().mean(), 26.5);
  EXPECT_EQ(a.runs_held_over_1m(), 2u);
  EXPECT_DOUBLE_EQ(a.start_overlaps().mean(), 50);
  EXPECT_EQ(check.treatments(1).runs_held_over_1m(), 0u);
  // Each run carries its own numbers, for claims.
  const pb::RescoredRun& run = report.treatments(0).runs(1).rescored(0);
  EXPECT_EQ(run.name(), "model");
  EXPECT_DOUBLE_EQ(run.as_evolved(), 32);
  EXPECT_DOUBLE_EQ(run.motors_held_travel(), 25);
  EXPECT_EQ(run.start_overlaps(), 60u);
}

TEST(PhysicsChecks, ACsvThatIsNotARescoresNamesTheLine) {
  pb::Report report = TwoByTwo();
  const Status wrong_header = AddPhysicsCheck("x", "a,b\n", "x.csv", "", &report);
  ASSERT_FALSE(wrong_header.ok());
  EXPECT_THAT(wrong_header.error(), HasSubstr("x.csv:1: not a rescore's CSV"));
  const Status unknown =
      AddPhysicsCheck("x", std::string(kHeader) + Rows("z", 0, 1, 1, 0, 0), "x.csv", "", &report);
  ASSERT_FALSE(unknown.ok());
  EXPECT_THAT(unknown.error(), HasSubstr("x.csv:2: treatment z is not in the sweep"));
  const Status garbled = AddPhysicsCheck(
      "x", std::string(kHeader) + "a,0,as-evolved,0,2,1,OK,nan,1,0,60,1\n", "x.csv", "", &report);
  ASSERT_FALSE(garbled.ok());
  EXPECT_THAT(garbled.error(), HasSubstr("x.csv:2: a number does not parse"));
}

constexpr char kClaims[] = R"(name: "physics"
treatment { id: "a" ribbon { segments: 60 motor_spacing: 30 } }
treatment { id: "b" ribbon { segments: 60 motor_spacing: 10 } }
claim { id: "recorded" statement: "b above a as recorded"
        comparisons { comparison { first: "b" second: "a" expect: GREATER } } }
claim { id: "rescored" statement: "a above b over solver seeds" rescored { }
        comparisons { comparison { first: "a" second: "b" expect: GREATER } } }
claim { id: "held" statement: "a travels further with motors held"
        rescored { measure: MOTORS_HELD_TRAVEL }
        comparisons { comparison { first: "a" second: "b" expect: GREATER } } }
claim { id: "other" statement: "under a rescore that was not run" rescored { name: "unpushed" }
        comparisons { comparison { first: "a" second: "b" expect: GREATER } } }
)";

TEST(RescoredClaims, AreTestedOnTheRescoresNumbersOnceAtTheEnd) {
  pb::Report report = TwoByTwo();
  ASSERT_TRUE(AddPhysicsCheck("model", Csv(), "model.csv", "", &report).ok());
  const Result<ClaimsPlan> claims = ParseClaims(kClaims, "c.txtpb");
  ASSERT_TRUE(claims.ok()) << claims.error();
  const Result<SweepPlan> plan = ParseSweep(kSweep, "s.txtpb");
  const pb::ClaimsReport checked = CheckClaims(*claims, *plan, report);
  ASSERT_EQ(checked.claims_size(), 4);
  EXPECT_EQ(checked.claims(0).final().verdict(), pb::HOLDS);  // Recorded: b 42.5, a 20.5.
  EXPECT_EQ(checked.claims(0).budget_size(), 2);
  const pb::ClaimResult& rescored = checked.claims(1);
  EXPECT_EQ(rescored.budget_size(), 1);
  EXPECT_DOUBLE_EQ(rescored.final().comparisons(0).difference_of_means(), 31 - 21);
  EXPECT_DOUBLE_EQ(rescored.treatments(0).final_best().mean(), 31);
  EXPECT_EQ(checked.claims(2).final().verdict(), pb::HOLDS);
  EXPECT_DOUBLE_EQ(checked.claims(2).final().comparisons(0).difference_of_means(), 26.5 - 0.2);
  EXPECT_EQ(checked.claims(3).final().verdict(), pb::NOT_IN_SWEEP);
  EXPECT_THAT(checked.claims(3).missing(0), HasSubstr("ribo-master rescore --name unpushed"));
}

TEST(RescoredClaims, OnlyComparisonsMayBeRescored) {
  const Result<ClaimsPlan> claims = ParseClaims(R"(name: "x"
treatment { id: "a" ribbon { segments: 60 motor_spacing: 30 } }
claim { id: "c" statement: "s" rescored { }
        fold_collision_share { treatments: "a" } }
)",
                                                "x.txtpb");
  ASSERT_FALSE(claims.ok());
  EXPECT_THAT(claims.error(), HasSubstr("x.txtpb:3"));
  EXPECT_THAT(claims.error(), HasSubstr("rescored applies to comparisons"));
}

}  // namespace
}  // namespace ribo
