// Several sweeps as one report: treatments named SWEEP/TREATMENT, runs renumbered with their
// checkpoints, what cannot be joined refused by directory, and claims that name a treatment by
// its plain name (when one sweep has it) or as SWEEP/TREATMENT.
#include "master/report/joined_sweeps.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "master/report/claims.h"
#include "master/report/report_data.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

SweepToJoin Sweep(const std::string& dir, const std::string& text,
                  std::map<std::uint32_t, pb::RunCheckpoint> checkpoints = {}) {
  Result<SweepPlan> plan = ParseSweep(text, dir + "/sweep.txtpb");
  EXPECT_TRUE(plan.ok()) << plan.error();
  return {dir, plan.ok() ? *plan : SweepPlan{}, std::move(checkpoints)};
}

pb::RunCheckpoint RunOf(std::uint32_t run, std::initializer_list<double> best) {
  pb::RunCheckpoint c;
  c.set_run(run);
  std::uint32_t g = 0;
  for (const double fitness : best) {
    pb::GenerationRecord* r = c.add_generations();
    r->set_generation(g++);
    r->set_evaluations(10ULL * g);
    r->set_best_fitness(fitness);
    r->set_best_segments(60);
  }
  c.set_best_fitness(*std::max_element(best.begin(), best.end()));
  return c;
}

constexpr char kX[] = R"(name: "x"
generations: 2
runs_per_treatment: 3
treatment { name: "a" ribbon { segments: 60 motor_spacing: 30 } }
treatment { name: "b" ribbon { segments: 60 motor_spacing: 15 } }
)";
constexpr char kY[] = R"(name: "y"
generations: 2
runs_per_treatment: 3
treatment { name: "a" ribbon { segments: 60 motor_spacing: 10 } }
)";

std::vector<std::string> Names(const SweepPlan& plan) {
  std::vector<std::string> names;
  for (const TreatmentPlan& t : plan.treatments) names.push_back(t.name);
  return names;
}

TEST(JoinSweeps, NamesTreatmentsBySweepAndRenumbersRunsWithTheirCheckpoints) {
  Result<JoinedSweeps> joined =
      JoinSweeps({Sweep("out/x", kX, {{4, RunOf(1, {1.0, 2.0})}}),
                  Sweep("out/y", kY, {{0, RunOf(0, {5.0, 6.0})}, {7, RunOf(7, {9.0})}})});
  ASSERT_TRUE(joined.ok()) << joined.error();
  EXPECT_EQ(joined->plan.name, "x + y");
  EXPECT_THAT(Names(joined->plan), ElementsAre("x/a", "x/b", "y/a"));
  EXPECT_THAT(joined->prefixes, ElementsAre("x/", "y/"));
  ASSERT_EQ(joined->plan.runs.size(), 9U);
  EXPECT_EQ(joined->plan.runs[6].treatment, 2U);  // y's first run.
  EXPECT_EQ(joined->plan.runs[6].run, 0U);
  // x's run 4 (b's second) keeps its index; y's run 0 is the joined run 6; y's "run 7" is a
  // file its plan does not name, and is left out.
  ASSERT_EQ(joined->checkpoints.size(), 2U);
  EXPECT_EQ(joined->checkpoints.at(4).best_fitness(), 2.0);
  EXPECT_EQ(joined->checkpoints.at(6).best_fitness(), 6.0);
  // A report of the joined sweeps holds each sweep's runs under its treatments.
  const pb::Report report = BuildReport(joined->plan, joined->checkpoints);
  ASSERT_NE(FindTreatment(report, "y/a"), nullptr);
  EXPECT_EQ(FindTreatment(report, "y/a")->final_best().mean(), 6.0);
  EXPECT_EQ(FindTreatment(report, "x/b")->final_best().mean(), 2.0);
}

TEST(JoinSweeps, OneSweepIsKeptAsItIs) {
  Result<JoinedSweeps> joined = JoinSweeps({Sweep("out/x", kX)});
  ASSERT_TRUE(joined.ok()) << joined.error();
  EXPECT_EQ(joined->plan.name, "x");
  EXPECT_THAT(Names(joined->plan), ElementsAre("a", "b"));
  EXPECT_THAT(joined->prefixes, ElementsAre(""));
}

TEST(JoinSweeps, RefusesWhatCannotShareAReportNamingTheDirectories) {
  Result<JoinedSweeps> twice = JoinSweeps({Sweep("out/x", kX), Sweep("out/x2", kX)});
  ASSERT_FALSE(twice.ok());
  EXPECT_THAT(twice.error(), HasSubstr("out/x and out/x2 are both sweeps named \"x\""));
  std::string longer = kY;
  longer.replace(longer.find("generations: 2"), 14, "generations: 5");
  Result<JoinedSweeps> budgets = JoinSweeps({Sweep("out/x", kX), Sweep("out/y", longer)});
  ASSERT_FALSE(budgets.ok());
  EXPECT_THAT(budgets.error(), HasSubstr("out/x has 2 generations and out/y 5"));
  std::string nameless = kY;
  nameless.erase(0, nameless.find('\n') + 1);
  Result<JoinedSweeps> unnamed = JoinSweeps({Sweep("out/x", kX), Sweep("out/z", nameless)});
  ASSERT_FALSE(unnamed.ok());
  EXPECT_THAT(unnamed.error(), HasSubstr("out/z: the sweep has no name"));
}

TEST(JoinSweeps, AClaimNamesATreatmentPlainlyWhenOneSweepHasItElseAsSweepSlashName) {
  std::map<std::uint32_t, pb::RunCheckpoint> x;
  std::map<std::uint32_t, pb::RunCheckpoint> y;
  for (std::uint32_t r = 0; r < 3; ++r) {
    x[r] = RunOf(r, {1.0 + r, 1.0 + r});        // x/a
    x[3 + r] = RunOf(r, {20.0 + r, 20.0 + r});  // x/b
    y[r] = RunOf(r, {10.0 + r, 10.0 + r});      // y/a
  }
  Result<JoinedSweeps> joined = JoinSweeps({Sweep("out/x", kX, x), Sweep("out/y", kY, y)});
  ASSERT_TRUE(joined.ok()) << joined.error();
  const pb::Report report = BuildReport(joined->plan, joined->checkpoints);
  Result<ClaimsPlan> claims = ParseClaims(R"(name: "c"
correction: NONE
treatment { id: "b" ribbon { segments: 60 motor_spacing: 15 } }
treatment { id: "y/a" ribbon { segments: 60 motor_spacing: 10 } }
treatment { id: "a" ribbon { segments: 60 motor_spacing: 30 } }
claim { id: "b-above-ya" statement: "x's b beats y's a"
        comparisons { comparison { first: "b" second: "y/a" expect: GREATER } } }
claim { id: "a-plain" statement: "two sweeps have an a"
        comparisons { comparison { first: "b" second: "a" expect: GREATER } } }
)",
                                          "c.txtpb");
  ASSERT_TRUE(claims.ok()) << claims.error();
  const pb::ClaimsReport checked = CheckClaims(*claims, joined->plan, report);
  ASSERT_EQ(checked.claims_size(), 2);
  EXPECT_EQ(checked.claims(0).final().verdict(), pb::HOLDS);
  EXPECT_EQ(checked.claims(1).final().verdict(), pb::NOT_IN_SWEEP);
  EXPECT_THAT(checked.claims(1).missing(),
              ElementsAre("a (several sweeps have a treatment a; name one as SWEEP/a)"));
}

TEST(JoinSweeps, AClaimsFileRefusesATreatmentIdOfMoreThanSweepAndName) {
  Result<ClaimsPlan> claims = ParseClaims(R"(name: "c"
correction: NONE
treatment { id: "x/y/z" ribbon { segments: 60 motor_spacing: 15 } }
claim { id: "k" statement: "s" fold_collision_share { treatments: "x/y/z" } }
)",
                                          "c.txtpb");
  ASSERT_FALSE(claims.ok());
  EXPECT_THAT(claims.error(), HasSubstr("c.txtpb:3:"));
  EXPECT_THAT(claims.error(), HasSubstr("or SWEEP/NAME for a report of several sweeps"));
}

}  // namespace
}  // namespace ribo
