// Sweep files: defaults merged under treatments, seeds, and errors with file, line and field.
#include "master/sweep/sweep_plan.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

namespace ribo {
namespace {

using ::testing::HasSubstr;

constexpr char kSweep[] = R"(name: "t"
base_seed: 7
generations: 4
runs_per_treatment: 2
defaults {
  ribbon { motor_spacing: 10 }
  simulation { steps: 200 }
  neat { population_size: 12 }
}
treatment { name: "a" ribbon { segments: 60 } }
treatment { name: "b" ribbon { segments: 150 motor_spacing: 30 } runs: 3 simulation { erp: 0.2 } }
treatment { name: "v" ribbon { variable { min_segments: 60 max_segments: 300 } } }
)";

TEST(SweepPlan, DefaultsAreMergedUnderEachTreatment) {
  Result<SweepPlan> plan = ParseSweep(kSweep, "t.txtpb");
  ASSERT_TRUE(plan.ok()) << plan.error();
  ASSERT_EQ(plan->treatments.size(), 3u);
  const TreatmentPlan& a = plan->treatments[0];
  EXPECT_EQ(a.layout.segments, 60u);
  EXPECT_EQ(a.layout.motor_spacing, 10u);
  EXPECT_EQ(a.simulation.steps(), 200u);
  EXPECT_EQ(a.neat.population_size, 12u);
  const TreatmentPlan& b = plan->treatments[1];
  EXPECT_EQ(b.layout.motor_spacing, 30u);  // The treatment's own value wins.
  EXPECT_EQ(b.simulation.steps(), 200u);
  EXPECT_EQ(b.simulation.erp(), 0.2);
  EXPECT_EQ(b.runs, 3u);
  EXPECT_TRUE(plan->treatments[2].layout.variable.has_value());
  EXPECT_EQ(plan->runs.size(), 2u + 3u + 2u);
  EXPECT_EQ(plan->generations, 4u);
}

TEST(SweepPlan, RunSeedsDependOnTreatmentNameNotOrder) {
  Result<SweepPlan> plan = ParseSweep(kSweep, "t.txtpb");
  ASSERT_TRUE(plan.ok());
  const std::uint64_t a0 = RunSeed(*plan, RunId{0, 0});
  EXPECT_NE(a0, RunSeed(*plan, RunId{0, 1}));
  EXPECT_NE(a0, RunSeed(*plan, RunId{1, 0}));
  // With treatment "a" moved to the end, its runs keep their seeds.
  std::string reordered = kSweep;
  const std::string line = "treatment { name: \"a\" ribbon { segments: 60 } }\n";
  reordered.erase(reordered.find(line), line.size());
  reordered += line;
  Result<SweepPlan> other = ParseSweep(reordered, "t.txtpb");
  ASSERT_TRUE(other.ok()) << other.error();
  EXPECT_EQ(other->treatments[2].name, "a");
  EXPECT_EQ(RunSeed(*other, RunId{2, 0}), a0);
  EXPECT_NE(plan->sweep_id, other->sweep_id);
  EXPECT_EQ(RunName(*plan, RunId{1, 2}), "b/run-02");
}

TEST(SweepPlan, AnUnsetFieldMeansTheDefaultOfTheModelTheSweepWasBegunUnder) {
  const std::string sweep =
      std::string(kSweep) + "treatment { name: \"g\" simulation { part_contacts: GROUND_ONLY } }\n";
  Result<SweepPlan> now = ParseSweep(sweep, "t.txtpb");
  ASSERT_TRUE(now.ok()) << now.error();
  EXPECT_FALSE(now->treatments[0].simulation.has_part_contacts());
  EXPECT_EQ(now->treatments[0].simulation.part_contacts(), ::ribo::v1::OVERLAPS_UNPUSHED);
  // Begun under model 2, whose default was ALL_PARTS: the sweep keeps it; a setting stays.
  Result<SweepPlan> before = ParseSweep(sweep, "t.txtpb", 2);
  ASSERT_TRUE(before.ok()) << before.error();
  EXPECT_EQ(before->treatments[0].simulation.part_contacts(), ::ribo::v1::ALL_PARTS);
  EXPECT_EQ(before->treatments[3].simulation.part_contacts(), ::ribo::v1::GROUND_ONLY);
  EXPECT_EQ(before->sweep_id, now->sweep_id);  // The file, not its reading, names the sweep.
}

TEST(SweepPlan, TypoNamesFileLineAndField) {
  std::string typo = kSweep;
  typo.replace(typo.find("runs: 3"), 7, "rnus: 3");
  Result<SweepPlan> plan = ParseSweep(typo, "t.txtpb");
  ASSERT_FALSE(plan.ok());
  EXPECT_THAT(plan.error(), HasSubstr("t.txtpb:11:"));
  EXPECT_THAT(plan.error(), HasSubstr("rnus"));
}

TEST(SweepPlan, BadValueNamesTheLineOfTheTreatmentField) {
  std::string bad = kSweep;
  bad.replace(bad.find("segments: 60 }"), 14, "segments: 65 }");
  Result<SweepPlan> plan = ParseSweep(bad, "t.txtpb");
  ASSERT_FALSE(plan.ok());
  EXPECT_THAT(plan.error(), HasSubstr("t.txtpb:10:"));
  EXPECT_THAT(plan.error(), HasSubstr("treatment \"a\""));
  EXPECT_THAT(plan.error(), HasSubstr("ribbon.segments 65"));
}

TEST(SweepPlan, BadValueInTheDefaultsNamesTheDefaults) {
  std::string bad = kSweep;
  bad.replace(bad.find("population_size: 12"), 19, "population_size: 1");
  Result<SweepPlan> plan = ParseSweep(bad, "t.txtpb");
  ASSERT_FALSE(plan.ok());
  EXPECT_THAT(plan.error(), HasSubstr("t.txtpb:8:"));
  EXPECT_THAT(plan.error(), HasSubstr("neat.population_size"));

  bad = kSweep;
  bad.replace(bad.find("steps: 200"), 10, "time_step_s: -1");
  plan = ParseSweep(bad, "t.txtpb");
  ASSERT_FALSE(plan.ok());
  EXPECT_THAT(plan.error(), HasSubstr("t.txtpb:7:"));
  EXPECT_THAT(plan.error(), HasSubstr("simulation.time_step_s"));
}

TEST(SweepPlan, NamesMustBeUniqueAndUsableInFileNames) {
  std::string dup = kSweep;
  dup.replace(dup.find("name: \"b\""), 9, "name: \"a\"");
  EXPECT_THAT(ParseSweep(dup, "t.txtpb").error(), HasSubstr("appears more than once"));
  std::string slash = kSweep;
  slash.replace(slash.find("name: \"b\""), 9, "name: \"b/c\"");
  EXPECT_THAT(ParseSweep(slash, "t.txtpb").error(), HasSubstr("t.txtpb:11:"));
  // "." and ".." would write a treatment's files into runs/ itself or the output's root.
  for (const char* dots : {".", "..", "..."}) {
    std::string text = kSweep;
    text.replace(text.find("name: \"b\""), 9, std::string("name: \"") + dots + "\"");
    EXPECT_THAT(ParseSweep(text, "t.txtpb").error(), HasSubstr("not only dots")) << dots;
  }
  std::string dotted = kSweep;
  dotted.replace(dotted.find("name: \"b\""), 9, "name: \"b.2\"");
  EXPECT_TRUE(ParseSweep(dotted, "t.txtpb").ok());
  EXPECT_THAT(ParseSweep("generations: 0 treatment { name: \"x\" }", "t.txtpb").error(),
              HasSubstr("generations must be at least 1"));
  EXPECT_THAT(ParseSweep("name: \"x\"", "t.txtpb").error(), HasSubstr("no treatment"));
}

}  // namespace
}  // namespace ribo

namespace ribo {
namespace {

Result<SweepPlan> ShippedSweep(const std::string& name) {
  const std::string path = std::string(RIBO_SOURCE_DIR) + "/deploy/sweeps/" + name;
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return ParseSweep(text.str(), path);
}

TEST(ShippedSweeps, Figure5HasTwelveTreatmentsOf40Runs) {
  Result<SweepPlan> plan = ShippedSweep("fig5.txtpb");
  ASSERT_TRUE(plan.ok()) << plan.error();
  EXPECT_EQ(plan->treatments.size(), 12u);
  EXPECT_EQ(plan->runs.size(), 480u);
  EXPECT_EQ(plan->generations, 500u);
  EXPECT_EQ(plan->treatments[0].neat.population_size, 100u);
  EXPECT_EQ(plan->treatments[8].layout.segments, 300u);
  EXPECT_EQ(plan->treatments[8].layout.motor_spacing, 30u);
  EXPECT_TRUE(plan->treatments[11].layout.variable.has_value());
}

TEST(ShippedSweeps, Figure7PairsCollisionsOnAndOff) {
  Result<SweepPlan> plan = ShippedSweep("fig7.txtpb");
  ASSERT_TRUE(plan.ok()) << plan.error();
  ASSERT_EQ(plan->treatments.size(), 6u);
  EXPECT_EQ(plan->runs.size(), 120u);
  EXPECT_EQ(plan->treatments[0].layout.collisions, CollisionMode::kOn);
  EXPECT_EQ(plan->treatments[1].layout.collisions, CollisionMode::kOff);
}

TEST(ShippedSweeps, TheFutureWorkSweepHasTheControllersAndTheRoughGround) {
  Result<SweepPlan> plan = ShippedSweep("future.txtpb");
  ASSERT_TRUE(plan.ok()) << plan.error();
  ASSERT_EQ(plan->treatments.size(), 4u);
  EXPECT_EQ(plan->treatments[0].controller, Controller::kAntiphase);
  EXPECT_EQ(plan->treatments[1].controller, Controller::kCppnPhase);
  EXPECT_EQ(plan->treatments[0].layout, plan->treatments[1].layout);
  EXPECT_EQ(plan->treatments[2].simulation.terrain(), ::ribo::v1::ROUGH);
  EXPECT_EQ(plan->treatments[3].simulation.terrain(), ::ribo::v1::ROUGH);
  EXPECT_EQ(plan->treatments[3].layout.motor_spacing, 30u);
}

TEST(ShippedSweeps, QuickSweepIsSmall) {
  Result<SweepPlan> plan = ShippedSweep("quick.txtpb");
  ASSERT_TRUE(plan.ok()) << plan.error();
  // Evaluations: the sweep takes about 2.5 minutes with two workers on two cores.
  EXPECT_LE(plan->runs.size() * plan->generations * plan->treatments[0].neat.population_size,
            11000u);
}

TEST(SweepPlan, WithGenerationsChangesTheOneValueAndKeepsTheRest) {
  const std::string text =
      "# 150 generations, for now\nname: \"g\"\ngenerations:  150  # the budget\n"
      "treatment { name: \"a\" ribbon { segments: 60 } }\n";
  Result<std::string> extended = WithGenerations(text, "g.txtpb", 500);
  ASSERT_TRUE(extended.ok()) << extended.error();
  EXPECT_EQ(*extended,
            "# 150 generations, for now\nname: \"g\"\ngenerations:  500  # the budget\n"
            "treatment { name: \"a\" ribbon { segments: 60 } }\n");
}

TEST(SweepPlan, WithGenerationsAppendsTheFieldWhereTheFileLeavesItOut) {
  Result<std::string> extended =
      WithGenerations("name: \"g\"\ntreatment { name: \"a\" }", "g.txtpb", 900);
  ASSERT_TRUE(extended.ok()) << extended.error();
  EXPECT_EQ(*extended, "name: \"g\"\ntreatment { name: \"a\" }\ngenerations: 900\n");
  Result<SweepPlan> plan = ParseSweep(*extended, "g.txtpb");
  ASSERT_TRUE(plan.ok()) << plan.error();
  EXPECT_EQ(plan->generations, 900u);
}

TEST(SweepPlan, WithGenerationsRefusesWhatItCannotRewriteSafely) {
  // A hexadecimal value: the digits it would replace are not the whole value.
  Result<std::string> hex = WithGenerations("name: \"g\"\ngenerations: 0x96\n", "g.txtpb", 500);
  ASSERT_FALSE(hex.ok());
  EXPECT_THAT(hex.error(), HasSubstr("g.txtpb:2: cannot set generations here"));
  EXPECT_FALSE(WithGenerations("generations: [", "g.txtpb", 500).ok());
}

}  // namespace
}  // namespace ribo
