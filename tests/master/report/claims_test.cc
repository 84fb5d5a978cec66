// Claims files read and checked, and claims evaluated on synthetic sweeps: one that holds, one
// contradicted, one not significant, one whose treatment is missing, and verdicts at a
// generation that use only the rows up to it.
#include "master/report/claims.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "master/report/report_data.h"
#include "master/report/statistics.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using ::testing::HasSubstr;

// Runs are numbered treatment by treatment: 0-3 "a", 4-7 "b", 8-11 "c", 12-15 "v".
constexpr char kSweep[] = R"(name: "s"
generations: 4
runs_per_treatment: 4
treatment { name: "a" ribbon { segments: 60 motor_spacing: 30 } }
treatment { name: "b" ribbon { segments: 60 motor_spacing: 15 } }
treatment { name: "c" ribbon { segments: 60 motor_spacing: 10 } }
treatment { name: "v" ribbon { variable { min_segments: 60 max_segments: 120 } motor_spacing: 30 } }
)";

// Uncorrected, so that each test's verdict is its own; ClaimsTest.HolmAdjustsTheFileAsOneFamily
// reads the same file corrected.
constexpr char kClaims[] = R"(name: "test"
correction: NONE
treatment { id: "a" ribbon { segments: 60 motor_spacing: 30 } }
treatment { id: "b" ribbon { segments: 60 motor_spacing: 15 } }
treatment { id: "ten" ribbon { segments: 60 motor_spacing: 10 } }
treatment { id: "v" ribbon { variable { min_segments: 60 max_segments: 120 } motor_spacing: 30 } }
treatment { id: "d" ribbon { segments: 300 motor_spacing: 30 } }
claim { id: "a-above-b" statement: "a beats b"
        comparisons { comparison { first: "a" second: "b" expect: GREATER } } }
claim { id: "b-above-a" statement: "b beats a"
        comparisons { comparison { first: "b" second: "a" expect: GREATER } } }
claim { id: "a-above-ten" statement: "a beats c, found by its ribbon"
        comparisons { comparison { first: "a" second: "ten" expect: GREATER } } }
claim { id: "a-above-d" statement: "a beats d"
        comparisons { comparison { first: "a" second: "d" expect: GREATER } } }
claim { id: "v-picks-60" statement: "v builds 60 segments" level: 0.1
        length_share { treatments: "v" segments: 60 min_share: 0.3 } }
claim { id: "a-rejects" statement: "a's first generations are mostly rejected"
        fold_collision_share { treatments: "a" generations: 2 min_share: 0.5 } }
)";

struct RunRows {
  std::vector<double> best;  // Per generation: the champion's fitness.
  std::vector<std::uint32_t> segments;
  std::vector<double> rejected;  // Share of fold collisions.
};

pb::RunCheckpoint Checkpoint(std::uint32_t run, const RunRows& rows) {
  pb::RunCheckpoint c;
  c.set_run(run);
  c.set_finished(true);
  double best = -1;
  for (std::size_t g = 0; g < rows.best.size(); ++g) {
    pb::GenerationRecord* r = c.add_generations();
    r->set_generation(static_cast<std::uint32_t>(g));
    r->set_evaluations(100 * (g + 1));
    r->set_best_fitness(rows.best[g]);
    r->set_best_segments(rows.segments.empty() ? 60 : rows.segments[g]);
    r->set_fold_collision_share(rows.rejected.empty() ? 0.0 : rows.rejected[g]);
    if (rows.best[g] > best) {
      best = rows.best[g];
      c.set_best_segments(r->best_segments());
    }
  }
  c.set_best_fitness(best);
  return c;
}

class ClaimsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto plan = ParseSweep(kSweep, "s.txtpb");
    ASSERT_TRUE(plan.ok()) << plan.error();
    plan_ = *plan;
    auto claims = ParseClaims(kClaims, "claims.txtpb");
    ASSERT_TRUE(claims.ok()) << claims.error();
    claims_ = *claims;
    // a: flat at 1 for two generations, then far above b (from generation 2).
    for (std::uint32_t r = 0; r < 4; ++r) {
      rows_[r] = {{1, 1, 10.0 + r, 10.0 + r}, {}, {0.9, 0.7 + 0.05 * r, 0.1, 0.1}};
    }
    // b: steady between 1 and 2.5.
    for (std::uint32_t r = 0; r < 4; ++r) rows_[4 + r] = {{1.0 + 0.5 * r, 1, 1, 1}, {}, {}};
    // c: overlapping a's final values.
    for (std::uint32_t r = 0; r < 4; ++r) rows_[8 + r] = {{10.5 + r, 0, 0, 0}, {}, {}};
    // v: its best robot so far has 60 segments in 3 of 4 runs from generation 1 on.
    rows_[12] = {{1, 2, 2, 2}, {120, 60, 120, 120}, {}};
    rows_[13] = {{1, 2, 3, 4}, {120, 60, 60, 60}, {}};
    rows_[14] = {{1, 2, 3, 4}, {120, 60, 60, 60}, {}};
    rows_[15] = {{5, 2, 3, 4}, {120, 60, 60, 60}, {}};
  }

  pb::ClaimsReport Check() const {
    std::map<std::uint32_t, pb::RunCheckpoint> checkpoints;
    for (const auto& [index, rows] : rows_) checkpoints[index] = Checkpoint(index % 4, rows);
    return CheckClaims(claims_, plan_, BuildReport(plan_, checkpoints));
  }

  static pb::ClaimResult Find(const pb::ClaimsReport& report, const std::string& id) {
    for (const pb::ClaimResult& c : report.claims()) {
      if (c.id() == id) return c;
    }
    ADD_FAILURE() << "no claim " << id;
    return {};
  }

  SweepPlan plan_;
  ClaimsPlan claims_;
  std::map<std::uint32_t, RunRows> rows_;
};

TEST_F(ClaimsTest, AClaimThatHolds) {
  const pb::ClaimResult c = Find(Check(), "a-above-b");
  EXPECT_EQ(c.final().verdict(), pb::HOLDS);
  EXPECT_EQ(c.final().generation(), 3u);
  ASSERT_EQ(c.final().comparisons_size(), 1);
  EXPECT_LT(c.final().comparisons(0).student_p(), 1e-4);
  EXPECT_LT(c.final().comparisons(0).welch_p(), 1e-3);
  EXPECT_DOUBLE_EQ(c.final().comparisons(0).difference_of_means(), 11.5 - 1.75);
  ASSERT_EQ(c.treatments_size(), 2);
  EXPECT_EQ(c.treatments(0).final_best().n(), 4u);
  EXPECT_DOUBLE_EQ(c.treatments(0).final_best().mean(), 11.5);
}

TEST_F(ClaimsTest, EachClaimNamesTheFigureThatShowsIt) {
  const pb::ClaimsReport report = Check();
  EXPECT_EQ(Find(report, "a-above-b").figure(), "fig5-final-best");
  EXPECT_EQ(Find(report, "v-picks-60").figure(), "lengths-chosen");
  EXPECT_EQ(Find(report, "a-rejects").figure(), "");
}

TEST(Claims, AComparisonOfCollisionsOnAndOffIsShownByFig7) {
  Result<SweepPlan> plan = ParseSweep(R"(name: "s"
generations: 1
runs_per_treatment: 1
treatment { name: "on" ribbon { segments: 60 motor_spacing: 30 } }
treatment { name: "off" ribbon { segments: 60 motor_spacing: 30 collision_mode: COLLISIONS_OFF } }
treatment { name: "ten" ribbon { segments: 60 motor_spacing: 10 } }
)",
                                      "s.txtpb");
  ASSERT_TRUE(plan.ok()) << plan.error();
  Result<ClaimsPlan> claims = ParseClaims(R"(name: "fig7"
treatment { id: "on" ribbon { segments: 60 motor_spacing: 30 } }
treatment { id: "off" ribbon { segments: 60 motor_spacing: 30 collision_mode: COLLISIONS_OFF } }
treatment { id: "ten" ribbon { segments: 60 motor_spacing: 10 } }
claim { id: "off-above-on" statement: "off beats on"
        comparisons { comparison { first: "off" second: "on" expect: GREATER } } }
claim { id: "mixed" statement: "off beats on and ten"
        comparisons { comparison { first: "off" second: "on" expect: GREATER }
                      comparison { first: "off" second: "ten" expect: GREATER } } }
)",
                                          "fig7.txtpb");
  ASSERT_TRUE(claims.ok()) << claims.error();
  std::map<std::uint32_t, pb::RunCheckpoint> checkpoints;
  for (std::uint32_t run = 0; run < 3; ++run)
    checkpoints[run] = Checkpoint(0, {{1.0 + run}, {}, {}});
  const pb::ClaimsReport report = CheckClaims(*claims, *plan, BuildReport(*plan, checkpoints));
  ASSERT_EQ(report.claims_size(), 2);
  EXPECT_EQ(report.claims(0).figure(), "fig7-collisions");
  EXPECT_EQ(report.claims(1).figure(), "fig5-final-best");  // Not every pair is on against off.
}

TEST_F(ClaimsTest, AClaimWhoseOppositeIsSignificantIsContradicted) {
  EXPECT_EQ(Find(Check(), "b-above-a").final().verdict(), pb::CONTRADICTED);
}

TEST_F(ClaimsTest, OverlappingSamplesAreNotSignificantEitherWay) {
  const pb::ClaimResult c = Find(Check(), "a-above-ten");
  EXPECT_EQ(c.final().verdict(), pb::NOT_SIGNIFICANT);
  EXPECT_GT(c.final().comparisons(0).student_p(), 0.05);
  // "ten" is no treatment's name: it was found by its ribbon.
  EXPECT_EQ(c.treatments(1).treatment(), "c");
}

TEST_F(ClaimsTest, AClaimWhoseTreatmentIsMissingNamesIt) {
  const pb::ClaimResult c = Find(Check(), "a-above-d");
  EXPECT_EQ(c.final().verdict(), pb::NOT_IN_SWEEP);
  ASSERT_EQ(c.missing_size(), 1);
  EXPECT_EQ(c.missing(0), "d");
  EXPECT_TRUE(c.budget().empty());
}

TEST_F(ClaimsTest, ThePapersFiguresAreKeptForEveryTreatmentCheckedOrNot) {
  auto claims = ParseClaims(std::string(kClaims) + R"(paper_budget: "500 generations"
complete_sweep: "all.txtpb"
claim { id: "figures" statement: "a and d as the paper has them"
        paper { treatment: "a" mean: 33 sd: 3 runs: 40 } paper { treatment: "d" mean: 12 }
        comparisons { comparison { first: "a" second: "d" expect: GREATER } } }
)",
                            "claims.txtpb");
  ASSERT_TRUE(claims.ok()) << claims.error();
  claims_ = *claims;
  const pb::ClaimsReport report = Check();
  EXPECT_EQ(Find(report, "figures").final().verdict(), pb::NOT_IN_SWEEP);  // No "d".
  EXPECT_EQ(report.paper_budget(), "500 generations");
  EXPECT_EQ(report.complete_sweep(), "all.txtpb");
  ASSERT_EQ(report.paper_figures_size(), 2);
  const pb::ClaimTreatmentResult& a = report.paper_figures(0);
  EXPECT_EQ(a.id(), "a");
  EXPECT_EQ(a.treatment(), "a");
  EXPECT_DOUBLE_EQ(a.paper().mean(), 33);
  EXPECT_EQ(a.paper().n(), 40u);
  EXPECT_EQ(a.final_best().n(), 4u);
  EXPECT_DOUBLE_EQ(a.final_best().mean(), 11.5);
  const pb::ClaimTreatmentResult& d = report.paper_figures(1);
  EXPECT_EQ(d.id(), "d");
  EXPECT_FALSE(d.has_treatment()) << "the sweep has no 300-segment ribbon";
  EXPECT_FALSE(d.has_final_best());
  EXPECT_DOUBLE_EQ(d.paper().mean(), 12);
}

TEST_F(ClaimsTest, TheVerdictAtAGenerationUsesOnlyTheRowsUpToIt) {
  const pb::ClaimsReport before = Check();
  const pb::ClaimResult c = Find(before, "a-above-b");
  ASSERT_EQ(c.budget_size(), 4);
  // a has not yet left b behind at generations 0 and 1.
  EXPECT_EQ(c.budget(0).verdict(), pb::NOT_SIGNIFICANT);
  EXPECT_EQ(c.budget(1).verdict(), pb::NOT_SIGNIFICANT);
  EXPECT_EQ(c.budget(2).verdict(), pb::HOLDS);

  // b catches up at generation 3 only: generation 2 is checked exactly as before.
  for (std::uint32_t r = 0; r < 4; ++r) rows_[4 + r].best[3] = 20.0 + r;
  const pb::ClaimsReport after = Check();
  const pb::ClaimResult d = Find(after, "a-above-b");
  for (int g = 0; g < 3; ++g) {
    EXPECT_EQ(d.budget(g).SerializeAsString(), c.budget(g).SerializeAsString()) << g;
  }
  EXPECT_EQ(d.budget(3).verdict(), pb::CONTRADICTED);
  EXPECT_EQ(d.final().verdict(), pb::CONTRADICTED);
}

TEST_F(ClaimsTest, AClaimUsesTheGenerationEveryRunReached) {
  rows_[5].best.resize(2);  // One run of b is at generation 1.
  const pb::ClaimResult c = Find(Check(), "a-above-b");
  EXPECT_EQ(c.final().generation(), 1u);
  EXPECT_EQ(c.budget_size(), 2);
  EXPECT_EQ(c.final().verdict(), pb::NOT_SIGNIFICANT);
}

TEST_F(ClaimsTest, LengthShareCountsTheBestRobotSoFar) {
  const pb::ClaimResult c = Find(Check(), "v-picks-60");
  // Generation 0: no run at 60 segments; from 1 on, each run's best so far has 60 segments but
  // run 15's (its best is generation 0's robot).
  EXPECT_EQ(c.budget(0).count(), 0u);
  EXPECT_EQ(c.budget(0).verdict(), pb::NOT_SIGNIFICANT);  // P(X = 0) = 0.7^4 = 0.24.
  EXPECT_EQ(c.final().count(), 3u);
  EXPECT_EQ(c.final().total(), 4u);
  EXPECT_DOUBLE_EQ(c.final().share(), 0.75);
  // P(X >= 3) for 4 trials of 0.3: 4 * 0.3^3 * 0.7 + 0.3^4.
  EXPECT_NEAR(c.final().p(), 4 * 0.027 * 0.7 + 0.0081, 1e-12);
  EXPECT_EQ(c.final().verdict(), pb::HOLDS);
}

TEST_F(ClaimsTest, FoldCollisionShareAveragesTheFirstGenerations) {
  const pb::ClaimResult c = Find(Check(), "a-rejects");
  // Runs: mean of 0.9 and 0.7 + 0.05 r over generations 0 and 1.
  EXPECT_NEAR(c.final().share(), 0.9 / 2 + (0.7 + 0.075) / 2, 1e-12);
  EXPECT_EQ(c.final().total(), 4u);
  EXPECT_EQ(c.final().verdict(), pb::HOLDS);
  // At generation 0 alone every run has 0.9: certainly above one half.
  EXPECT_EQ(c.budget(0).verdict(), pb::HOLDS);
  EXPECT_DOUBLE_EQ(c.budget(0).share(), 0.9);
}

TEST_F(ClaimsTest, ATreatmentOfTheSameNameWithAnotherRibbonIsMissing) {
  const std::string text = std::string(kClaims) +
                           "treatment { id: \"c\" ribbon { segments: 150 motor_spacing: 10 } }\n"
                           "claim { id: \"x\" statement: \"x\" comparisons { comparison { first: "
                           "\"a\" second: \"c\" expect: GREATER } } }\n";
  auto claims = ParseClaims(text, "claims.txtpb");
  ASSERT_TRUE(claims.ok()) << claims.error();
  claims_ = *claims;
  const pb::ClaimResult c = Find(Check(), "x");
  EXPECT_EQ(c.final().verdict(), pb::NOT_IN_SWEEP);
  EXPECT_THAT(c.missing(0), HasSubstr("has another ribbon"));
}

TEST_F(ClaimsTest, ATreatmentOfTheSameNameWithAnotherControllerIsMissing) {
  // "c" of the sweep has the paper's gait; a claim about its co-evolved twin must not take it,
  // by name or by ribbon.
  const std::string text = std::string(kClaims) +
                           "treatment { id: \"c\" ribbon { segments: 60 motor_spacing: 10 } "
                           "simulation { controller: CPPN_PHASE } }\n"
                           "treatment { id: \"c2\" ribbon { segments: 60 motor_spacing: 10 } "
                           "simulation { controller: CPPN_PHASE } }\n"
                           "claim { id: \"x\" statement: \"x\" comparisons { comparison { first: "
                           "\"a\" second: \"c\" expect: GREATER } } }\n"
                           "claim { id: \"y\" statement: \"y\" comparisons { comparison { first: "
                           "\"a\" second: \"c2\" expect: GREATER } } }\n";
  auto claims = ParseClaims(text, "claims.txtpb");
  ASSERT_TRUE(claims.ok()) << claims.error();
  claims_ = *claims;
  const pb::ClaimsReport report = Check();
  EXPECT_EQ(Find(report, "x").final().verdict(), pb::NOT_IN_SWEEP);
  EXPECT_THAT(Find(report, "x").missing(0), HasSubstr("has another simulation"));
  EXPECT_EQ(Find(report, "y").final().verdict(), pb::NOT_IN_SWEEP);
  EXPECT_EQ(Find(report, "y").missing(0), "c2");
  // Nor a claim about rough ground the sweep's flat treatment of that name.
  auto rough = ParseClaims(std::string(kClaims) +
                               "treatment { id: \"c\" ribbon { segments: 60 motor_spacing: 10 } "
                               "simulation { terrain: ROUGH } }\n"
                               "claim { id: \"z\" statement: \"z\" comparisons { comparison { "
                               "first: \"a\" second: \"c\" expect: GREATER } } }\n",
                           "claims.txtpb");
  ASSERT_TRUE(rough.ok()) << rough.error();
  claims_ = *rough;
  EXPECT_THAT(Find(Check(), "z").missing(0), HasSubstr("has another simulation"));
  claims_ = *claims;
  // Nor, by its ribbon, a treatment of other settings: a claim about a changed fold threshold is
  // not about the sweep's default "a".
  auto threshold =
      ParseClaims(std::string(kClaims) +
                      "treatment { id: \"q\" ribbon { segments: 60 motor_spacing: 30 } "
                      "simulation { fold_threshold: 0.6 } }\n"
                      "claim { id: \"w\" statement: \"w\" comparisons { comparison { "
                      "first: \"q\" second: \"b\" expect: GREATER } } }\n",
                  "claims.txtpb");
  ASSERT_TRUE(threshold.ok()) << threshold.error();
  claims_ = *threshold;
  EXPECT_EQ(Find(Check(), "w").final().verdict(), pb::NOT_IN_SWEEP);
  EXPECT_EQ(Find(Check(), "w").missing(0), "q");
  // A population of another size is budget, and matches.
  auto smaller = ParseClaims(std::string(kClaims) +
                                 "treatment { id: \"p\" ribbon { segments: 60 motor_spacing: 30 } "
                                 "neat { population_size: 30 } }\n"
                                 "claim { id: \"u\" statement: \"u\" comparisons { comparison { "
                                 "first: \"p\" second: \"b\" expect: GREATER } } }\n",
                             "claims.txtpb");
  ASSERT_TRUE(smaller.ok()) << smaller.error();
  claims_ = *smaller;
  EXPECT_NE(Find(Check(), "u").final().verdict(), pb::NOT_IN_SWEEP);
  claims_ = *claims;
  // The paper's model is what a claim means when it states no settings.
  EXPECT_NE(Find(report, "a-above-ten").final().verdict(), pb::NOT_IN_SWEEP);
}

TEST_F(ClaimsTest, EveryComparisonCarriesItsIntervalRankTestAndEffectSize) {
  const pb::ClaimComparisonResult c = Find(Check(), "a-above-b").final().comparisons(0);
  // a = 10..13 against b = 1, 1.5, 2, 2.5: every run of a beats every run of b.
  EXPECT_LT(c.ci_low(), 11.5 - 1.75);
  EXPECT_GT(c.ci_high(), 11.5 - 1.75);
  EXPECT_GT(c.ci_low(), 0.0);
  EXPECT_DOUBLE_EQ(c.a12(), 1.0);
  EXPECT_DOUBLE_EQ(c.mann_whitney_u(), 16.0);
  EXPECT_NEAR(c.mann_whitney_p(), 2.0 / 70.0, 1e-12);  // Exact: 2 of the C(8, 4) orders.
  EXPECT_DOUBLE_EQ(c.p(), c.student_p());              // The claim's test is Student's.
  EXPECT_DOUBLE_EQ(c.adjusted_p(), c.p());             // The fixture is uncorrected.
}

TEST_F(ClaimsTest, HolmAdjustsTheFileAsOneFamily) {
  const pb::ClaimsReport raw = Check();
  claims_.claims.set_correction(pb::HOLM);
  const pb::ClaimsReport holm = Check();
  // The final family: the comparisons of a-above-b, b-above-a and a-above-ten, and both
  // directions of the two share claims (a-above-d is not in the sweep).
  std::vector<double> p;
  for (const pb::ClaimResult& c : raw.claims()) {
    if (c.final().verdict() == pb::NOT_IN_SWEEP) continue;
    for (const pb::ClaimComparisonResult& x : c.final().comparisons()) p.push_back(x.p());
    if (c.final().comparisons().empty()) {
      p.push_back(c.final().p());
      p.push_back(c.final().opposite_p());
    }
  }
  ASSERT_EQ(p.size(), 7u);
  const std::vector<double> adjusted = HolmAdjusted(p);
  std::size_t i = 0;
  for (const pb::ClaimResult& c : holm.claims()) {
    if (c.final().verdict() == pb::NOT_IN_SWEEP) continue;
    EXPECT_EQ(c.final().family_size(), 7u) << c.id();
    for (const pb::ClaimComparisonResult& x : c.final().comparisons())
      EXPECT_DOUBLE_EQ(x.adjusted_p(), adjusted[i++]) << c.id();
    if (c.final().comparisons().empty()) {
      EXPECT_DOUBLE_EQ(c.final().adjusted_p(), adjusted[i++]) << c.id();
      EXPECT_DOUBLE_EQ(c.final().adjusted_opposite_p(), adjusted[i++]) << c.id();
    }
  }
  // v-picks-60's p of 0.084 holds at its level of 0.1 alone, not in a family of seven.
  EXPECT_LT(Find(raw, "v-picks-60").final().p(), 0.1);
  EXPECT_EQ(Find(raw, "v-picks-60").final().verdict(), pb::HOLDS);
  EXPECT_EQ(Find(holm, "v-picks-60").final().verdict(), pb::NOT_SIGNIFICANT);
  // a's lead over b survives the correction.
  EXPECT_EQ(Find(holm, "a-above-b").final().verdict(), pb::HOLDS);
}

// Claims of no difference on the fixture's sweep: a (10..13) against c (10.5..13.5), and a
// against b (far below).
class EquivalenceTest : public ClaimsTest {
 protected:
  pb::ClaimResult CheckWith(const std::string& margin, const std::string& second = "ten") {
    auto claims = ParseClaims(std::string(kClaims) + R"(claim { id: "same" statement: "s" )" +
                                  margin + R"( comparisons { comparison { first: "a" second: ")" +
                                  second + "\" expect: NO_DIFFERENCE } } }\n",
                              "claims.txtpb");
    EXPECT_TRUE(claims.ok()) << claims.error();
    if (!claims.ok()) return {};
    claims_ = *claims;
    return Find(Check(), "same");
  }
};

TEST_F(EquivalenceTest, TwoCloseSamplesAreEquivalentWithinAWideMargin) {
  const pb::ClaimResult c = CheckWith("margin { absolute: 3 }");
  const pb::ClaimComparisonResult& x = c.final().comparisons(0);
  EXPECT_DOUBLE_EQ(x.margin(), 3.0);
  // Difference -0.5, Welch's standard error sqrt(5/6), 6 degrees of freedom: the larger
  // one-sided p is that of -0.5 + 3 against 0.
  EXPECT_NEAR(x.equivalence_p(), UpperTPValue(2.5 / std::sqrt(5.0 / 6.0), 6.0), 1e-12);
  EXPECT_LT(x.equivalence_p(), 0.05);
  EXPECT_EQ(x.verdict(), pb::HOLDS);
  EXPECT_EQ(ComparisonVerdictName(x), "equivalent");
  EXPECT_EQ(c.final().verdict(), pb::HOLDS);
  EXPECT_EQ(c.margin(), "+-3.00");
}

TEST_F(EquivalenceTest, ANarrowMarginLeavesItInconclusive) {
  // Not significantly different, yet not shown equal either: absence of evidence.
  const pb::ClaimResult c = CheckWith("margin { absolute: 0.5 }");
  const pb::ClaimComparisonResult& x = c.final().comparisons(0);
  EXPECT_GT(x.p(), 0.05);
  EXPECT_GT(x.equivalence_p(), 0.05);
  EXPECT_EQ(x.verdict(), pb::INCONCLUSIVE);
  EXPECT_EQ(c.final().verdict(), pb::INCONCLUSIVE);
  EXPECT_EQ(VerdictName(c.final().verdict()), "inconclusive");
}

TEST_F(EquivalenceTest, ASignificantDifferenceOutsideTheMarginIsDifferent) {
  const pb::ClaimResult c = CheckWith("margin { absolute: 1 }", "b");
  EXPECT_EQ(c.final().comparisons(0).verdict(), pb::CONTRADICTED);
  EXPECT_EQ(ComparisonVerdictName(c.final().comparisons(0)), "different");
  EXPECT_EQ(c.final().verdict(), pb::CONTRADICTED);
}

TEST_F(EquivalenceTest, AShareOfThePapersMeanIsTheMargin) {
  const pb::ClaimResult c =
      CheckWith("paper { treatment: \"ten\" mean: 40 } margin { share_of_paper: 0.05 }");
  EXPECT_DOUBLE_EQ(c.final().comparisons(0).margin(), 2.0);
  const pb::ClaimResult d = CheckWith(
      R"(paper { treatment: "a" mean: -20 } margin { share_of_paper: 0.1 reference: "a" })");
  EXPECT_DOUBLE_EQ(d.final().comparisons(0).margin(), 2.0);
  EXPECT_EQ(d.margin(), "+-10% of the paper's mean of a (2.00)");
}

TEST_F(ClaimsTest, ARankTestReadsTheDirectionFromA12) {
  auto claims = ParseClaims(std::string(kClaims) +
                                "claim { id: \"ranks\" statement: \"r\" test: MANN_WHITNEY "
                                "comparisons { comparison { first: \"b\" second: \"a\" "
                                "expect: GREATER } } }\n",
                            "claims.txtpb");
  ASSERT_TRUE(claims.ok()) << claims.error();
  claims_ = *claims;
  const pb::ClaimResult c = Find(Check(), "ranks");
  EXPECT_NEAR(c.final().comparisons(0).p(), 2.0 / 70.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.final().comparisons(0).a12(), 0.0);
  EXPECT_EQ(c.final().verdict(), pb::CONTRADICTED);
}

TEST_F(ClaimsTest, OneRunIsNotTestableAndSaysWhy) {
  std::map<std::uint32_t, RunRows> one = {{0, rows_[0]}, {4, rows_[4]}, {5, rows_[5]}};
  rows_ = one;
  const pb::ClaimResult c = Find(Check(), "a-above-b");
  ASSERT_EQ(c.final().comparisons_size(), 1);
  EXPECT_EQ(c.final().comparisons(0).verdict(), pb::NOT_TESTABLE);
  EXPECT_EQ(c.final().comparisons(0).untestable(), "a has 1 run; a test needs 2 of each");
  EXPECT_FALSE(c.final().comparisons(0).has_p());
  EXPECT_EQ(c.final().verdict(), pb::NOT_TESTABLE);
  EXPECT_EQ(VerdictName(c.final().verdict()), "not testable");
}

// Errors name the file, line and field.
std::string ParseError(const std::string& text) {
  auto claims = ParseClaims(text, "mine.txtpb");
  EXPECT_FALSE(claims.ok());
  return claims.ok() ? "" : claims.error();
}

constexpr char kTreatments[] = R"(treatment { id: "a" ribbon { segments: 60 motor_spacing: 30 } }
treatment { id: "b" ribbon { segments: 60 motor_spacing: 15 } }
)";

TEST(ParseClaims, ATypoNamesTheLineAndTheWord) {
  const std::string error =
      ParseError(std::string(kTreatments) + "claim { id: \"x\" statment: \"y\" }\n");
  EXPECT_THAT(error, HasSubstr("mine.txtpb:3:"));
  EXPECT_THAT(error, HasSubstr("statment"));
}

TEST(ParseClaims, AnUndeclaredTreatmentNamesTheField) {
  const std::string error = ParseError(
      std::string(kTreatments) +
      "claim { id: \"x\" statement: \"y\"\n"
      "  comparisons { comparison { first: \"a\" second: \"zz\" expect: GREATER } } }\n");
  EXPECT_THAT(error, HasSubstr("mine.txtpb:4:"));
  EXPECT_THAT(error, HasSubstr("claim[0].comparisons.comparison[0].second"));
  EXPECT_THAT(error, HasSubstr("\"zz\", which the file does not declare"));
}

TEST(ParseClaims, ImpossibleComparisonsAreErrors) {
  const std::string head = std::string(kTreatments) + "claim { id: \"x\" statement: \"y\"\n";
  EXPECT_THAT(
      ParseError(head +
                 "  comparisons { comparison { first: \"a\" second: \"a\" expect: GREATER } } }\n"),
      HasSubstr("compares \"a\" with itself"));
  EXPECT_THAT(ParseError(head + "  comparisons { comparison { first: \"a\" second: \"b\" } } }\n"),
              HasSubstr("needs an expectation"));
  EXPECT_THAT(ParseError(head + "  level: 1.5 comparisons { comparison { first: \"a\" second: "
                                "\"b\" expect: GREATER } } }\n"),
              HasSubstr("mine.txtpb:4:3: claim[0].level"));
  EXPECT_THAT(ParseError(head + "  comparisons { comparison { first: \"a\" second: \"b\" expect: "
                                "GREATER } min_significant: 2 } }\n"),
              HasSubstr("min_significant 2 is more than its 1 comparisons"));
  EXPECT_THAT(ParseError(head + "}\n"), HasSubstr("states no test"));
  EXPECT_THAT(
      ParseError(head + "  length_share { treatments: \"a\" segments: 60 min_share: 1 } }\n"),
      HasSubstr("claim[0].length_share.min_share"));
  EXPECT_THAT(
      ParseError(
          std::string(kTreatments) +
          "treatment { id: \"c\" ribbon { segments: 50 motor_spacing: 30 } }\n"
          "claim { id: \"x\" statement: \"y\" fold_collision_share { treatments: \"a\" } }\n"),
      HasSubstr("mine.txtpb:3:"));
  EXPECT_THAT(
      ParseError(
          std::string(kTreatments) +
          "claim { id: \"x\" statement: \"y\" fold_collision_share { treatments: \"a\" } }\n"
          "claim { id: \"x\" statement: \"z\" fold_collision_share { treatments: \"b\" } }\n"),
      HasSubstr("mine.txtpb:4:9: claim[1].id: claim \"x\" appears more than once"));
}

TEST(ParseClaims, NoDifferenceNeedsAMarginAndAMarginNeedsItsReference) {
  const std::string head = std::string(kTreatments) + "claim { id: \"x\" statement: \"y\"\n";
  const std::string same =
      "  comparisons { comparison { first: \"a\" second: \"b\" expect: NO_DIFFERENCE } } }\n";
  EXPECT_THAT(ParseError(head + same),
              HasSubstr("mine.txtpb:4:53: claim[0].comparisons.comparison[0].expect: claim \"x\" "
                        "expects NO_DIFFERENCE without a margin"));
  EXPECT_THAT(ParseError(head + "  margin { share_of_paper: 0.1 }\n" + same),
              HasSubstr("claim[0].comparisons.comparison[0].second: claim \"x\": its margin is a "
                        "share of the paper's mean of \"b\""));
  EXPECT_THAT(ParseError(head + "  margin { absolute: 1 share_of_paper: 0.1 }\n" + same),
              HasSubstr("mine.txtpb:4:3: claim[0].margin: claim \"x\": a margin is either"));
  EXPECT_THAT(ParseError(head + "  margin { absolute: -1 }\n" + same),
              HasSubstr("claim[0].margin.absolute"));
  EXPECT_THAT(ParseError(head + "  margin { share_of_paper: 0.1 reference: \"a\" }\n" + same),
              HasSubstr("claim[0].margin.reference: claim \"x\": the claim's paper figures give "
                        "no mean of \"a\""));
  EXPECT_THAT(ParseError(head + "  margin { absolute: 1 } length_share { treatments: \"a\" "
                                "segments: 60 } }\n"),
              HasSubstr("a margin applies to comparisons only"));
  EXPECT_THAT(ParseError("correction: CORRECTION_UNSPECIFIED\n" + head +
                         "  margin { absolute: 1 }\n" + same),
              HasSubstr("mine.txtpb:1:1: correction: correction must be HOLM or NONE"));
  EXPECT_TRUE(ParseClaims(head + "  margin { absolute: 1 }\n" + same, "mine.txtpb").ok());
}

TEST(ParseClaims, ThePapersClaimsFileParsesWithEveryFinding) {
  std::ifstream file(RIBO_SOURCE_DIR "/deploy/claims/ribosomal-robots.txtpb");
  std::stringstream text;
  text << file.rdbuf();
  auto claims = ParseClaims(text.str(), "ribosomal-robots.txtpb");
  ASSERT_TRUE(claims.ok()) << claims.error();
  EXPECT_GE(claims->claims.claim_size(), 10);
  EXPECT_EQ(claims->claims.treatment_size(), 15);
}

TEST(ParseClaims, TheFutureWorkClaimsParseAndNameTheCoEvolvedController) {
  std::ifstream file(RIBO_SOURCE_DIR "/deploy/claims/future.txtpb");
  std::stringstream text;
  text << file.rdbuf();
  auto claims = ParseClaims(text.str(), "future.txtpb");
  ASSERT_TRUE(claims.ok()) << claims.error();
  EXPECT_EQ(claims->claims.claim_size(), 4);
  const auto& models = claims->models;
  EXPECT_EQ(
      std::count_if(models.begin(), models.end(),
                    [](const auto& m) { return m.physics.terrain.kind == TerrainKind::kRough; }),
      2);
  EXPECT_EQ(
      std::count_if(models.begin(), models.end(),
                    [](const auto& m) { return m.physics.controller == Controller::kCppnPhase; }),
      1);
}

// The text of a file of the repository.
std::string SourceFile(const std::string& path) {
  std::ifstream file(RIBO_SOURCE_DIR "/" + path);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// A report of `sweep` with `runs` runs of every treatment, for checking which claims it can
// test: one generation, at 0, 1, ...
pb::Report RunsOfEach(const SweepPlan& sweep, int runs, std::uint32_t segments = 60) {
  pb::Report report;
  for (const TreatmentPlan& t : sweep.treatments) {
    pb::TreatmentResult* result = report.add_treatments();
    result->set_name(t.name);
    for (int r = 0; r < runs; ++r) {
      pb::RunResult* run = result->add_runs();
      run->add_best_so_far(r);
      run->add_best_segments_so_far(segments);
      run->add_fold_collision_share(0.5);
    }
  }
  return report;
}

TEST(ParseClaims, TheQuickSweepChecksThePapersClaimsOnItsRibbons) {
  auto claims = ParseClaims(SourceFile("deploy/claims/ribosomal-robots.txtpb"), "claims");
  ASSERT_TRUE(claims.ok()) << claims.error();
  auto sweep = ParseSweep(SourceFile("deploy/sweeps/quick.txtpb"), "quick.txtpb");
  ASSERT_TRUE(sweep.ok()) << sweep.error();
  const pb::ClaimsReport checked = CheckClaims(*claims, *sweep, RunsOfEach(*sweep, 4));
  std::vector<std::string> in_sweep;
  for (const pb::ClaimResult& c : checked.claims()) {
    if (c.final().verdict() != pb::NOT_IN_SWEEP) in_sweep.push_back(c.id());
  }
  EXPECT_THAT(in_sweep, ::testing::UnorderedElementsAre("60-dip-x15", "collisions-off-higher"));
}

TEST(ParseClaims, TheCompleteSweepHasEveryTreatmentThePapersClaimsName) {
  auto claims = ParseClaims(SourceFile("deploy/claims/ribosomal-robots.txtpb"), "claims");
  ASSERT_TRUE(claims.ok());
  ASSERT_EQ(claims->claims.complete_sweep(), "deploy/sweeps/repro.txtpb");
  const std::string sweep_text = SourceFile(claims->claims.complete_sweep());
  // Under this model, and as a sweep begun under model 2 reads: the claims name treatments, and
  // their unset fields mean what they meant to the sweep (part_contacts ALL_PARTS then).
  for (const std::uint32_t model : {std::uint32_t{2}, std::uint32_t{pb::MODEL_VERSION_CURRENT}}) {
    auto sweep = ParseSweep(sweep_text, "repro.txtpb", model);
    ASSERT_TRUE(sweep.ok());
    const pb::ClaimsReport checked = CheckClaims(*claims, *sweep, RunsOfEach(*sweep, 2));
    for (const pb::ClaimResult& c : checked.claims()) {
      EXPECT_TRUE(c.missing().empty())
          << "model " << model << ": " << c.id() << ": " << c.missing(0);
    }
  }
}

}  // namespace
}  // namespace ribo

namespace ribo {
namespace {

// `model`: the model version it is read under (ParseSweep).
Result<SweepPlan> ShippedSweepFile(const std::string& name,
                                   std::uint32_t model = pb::MODEL_VERSION_CURRENT) {
  std::ifstream file(std::string(RIBO_SOURCE_DIR) + "/deploy/sweeps/" + name);
  std::stringstream text;
  text << file.rdbuf();
  return ParseSweep(text.str(), name, model);
}

TEST(ParseClaims, TheReadingsSweepsHaveEveryTreatmentTheirClaimsNameUnderItsReading) {
  std::ifstream claims_file(RIBO_SOURCE_DIR "/deploy/claims/readings.txtpb");
  std::stringstream claims_text;
  claims_text << claims_file.rdbuf();
  auto claims = ParseClaims(claims_text.str(), "readings.txtpb");
  ASSERT_TRUE(claims.ok()) << claims.error();
  auto sweep = ShippedSweepFile("readings.txtpb");
  auto second = ShippedSweepFile("readings-bias.txtpb");
  ASSERT_TRUE(sweep.ok()) << sweep.error();
  ASSERT_TRUE(second.ok()) << second.error();
  EXPECT_EQ(claims->claims.claim_size(), 14);
  ASSERT_EQ(sweep->treatments.size(), 18u);
  const auto count = [&](auto&& pred) {
    return std::count_if(sweep->treatments.begin(), sweep->treatments.end(), pred);
  };
  EXPECT_EQ(count([](const TreatmentPlan& t) {
              return t.folding.geometry == FoldGeometry::kDiagonalCrease;
            }),
            6);
  EXPECT_EQ(count([](const TreatmentPlan& t) { return t.simulation.drive() == pb::VELOCITY_SINE; }),
            6);
  EXPECT_EQ(count([](const TreatmentPlan& t) { return t.simulation.amplitude_rad() == 1.0; }), 6);
  EXPECT_EQ(std::count_if(second->treatments.begin(), second->treatments.end(),
                          [](const TreatmentPlan& t) {
                            return t.folding.bias_input == BiasInput::kAbsPosition;
                          }),
            4);
  // Each claim is tested by exactly one of the two sweeps, under the reading it names.
  const pb::ClaimsReport first_checked = CheckClaims(*claims, *sweep, RunsOfEach(*sweep, 2, 150));
  const pb::ClaimsReport second_checked =
      CheckClaims(*claims, *second, RunsOfEach(*second, 2, 150));
  int tested_first = 0;
  int tested_second = 0;
  for (int i = 0; i < claims->claims.claim_size(); ++i) {
    const bool first = first_checked.claims(i).missing().empty();
    const bool in_second = second_checked.claims(i).missing().empty();
    EXPECT_NE(first, in_second) << first_checked.claims(i).id();
    tested_first += first;
    tested_second += in_second;
  }
  EXPECT_EQ(tested_first, 9);
  EXPECT_EQ(tested_second, 5);
  // The paper's figures travel with each treatment that has them, for the report's chart.
  ASSERT_EQ(first_checked.claims(0).treatments_size(), 2);
  EXPECT_EQ(first_checked.claims(0).treatments(0).paper().mean(), 24.33);
  EXPECT_EQ(first_checked.claims(0).treatments(0).paper().n(), 40u);
  EXPECT_EQ(first_checked.claims(0).treatments(1).paper().sd(), 2.74);
  EXPECT_FALSE(first_checked.claims(8).treatments(0).has_paper());  // What motors are worth.
}

TEST(ParseClaims, TheSearchSweepTestsEverySearchClaimUnderItsMode) {
  std::ifstream claims_file(RIBO_SOURCE_DIR "/deploy/claims/search.txtpb");
  std::stringstream claims_text;
  claims_text << claims_file.rdbuf();
  auto claims = ParseClaims(claims_text.str(), "search.txtpb");
  ASSERT_TRUE(claims.ok()) << claims.error();
  auto sweep = ShippedSweepFile("search.txtpb");
  ASSERT_TRUE(sweep.ok()) << sweep.error();
  EXPECT_EQ(claims->claims.claim_size(), 9);
  ASSERT_EQ(sweep->treatments.size(), 12u);
  EXPECT_EQ(sweep->generations, 100u);
  const auto count = [&](SearchMode mode, bool graded) {
    return std::count_if(sweep->treatments.begin(), sweep->treatments.end(),
                         [&](const TreatmentPlan& t) {
                           return t.neat.search == mode && t.neat.graded_rejection == graded;
                         });
  };
  EXPECT_EQ(count(SearchMode::kObjective, false), 3);
  EXPECT_EQ(count(SearchMode::kObjective, true), 3);
  EXPECT_EQ(count(SearchMode::kNovelty, false), 3);
  EXPECT_EQ(count(SearchMode::kMapElites, false), 3);
  const pb::ClaimsReport checked = CheckClaims(*claims, *sweep, RunsOfEach(*sweep, 2, 300));
  for (const pb::ClaimResult& c : checked.claims()) {
    EXPECT_TRUE(c.missing().empty()) << c.id() << ": " << c.missing(0);
  }
  // The objective treatments are the reproduction's: the same names, seeds and settings.
  auto repro = ShippedSweepFile("repro.txtpb");
  ASSERT_TRUE(repro.ok()) << repro.error();
  for (std::uint32_t t = 0; t < sweep->treatments.size(); ++t) {
    const TreatmentPlan& treatment = sweep->treatments[t];
    if (treatment.neat.search != SearchMode::kObjective || treatment.neat.graded_rejection)
      continue;
    const auto same =
        std::find_if(repro->treatments.begin(), repro->treatments.end(),
                     [&](const TreatmentPlan& r) { return r.name == treatment.name; });
    ASSERT_NE(same, repro->treatments.end()) << treatment.name;
    EXPECT_EQ(same->layout, treatment.layout);
    EXPECT_EQ(same->neat, treatment.neat);
    const auto in_repro = static_cast<std::uint32_t>(same - repro->treatments.begin());
    EXPECT_EQ(RunSeed(*sweep, {t, 3}), RunSeed(*repro, {in_repro, 3})) << treatment.name;
  }
}

}  // namespace
}  // namespace ribo

namespace ribo {
namespace {

TEST(ParseClaims, ThePhysicsClaimsNameOnlyTreatmentsOfThePhysicsSweeps) {
  std::ifstream claims_file(RIBO_SOURCE_DIR "/deploy/claims/physics.txtpb");
  std::stringstream claims_text;
  claims_text << claims_file.rdbuf();
  auto claims = ParseClaims(claims_text.str(), "physics.txtpb");
  ASSERT_TRUE(claims.ok()) << claims.error();
  auto today = ShippedSweepFile("physics-today.txtpb");
  auto factorial = ShippedSweepFile("physics-factorial.txtpb");
  ASSERT_TRUE(today.ok()) << today.error();
  ASSERT_TRUE(factorial.ok()) << factorial.error();
  // Today's cell is paper-runs' runs 0-19 as run under model 2: the same names, base seed and
  // settings.
  auto paper_runs = ShippedSweepFile("paper-runs.txtpb", 2);
  ASSERT_TRUE(paper_runs.ok()) << paper_runs.error();
  EXPECT_EQ(today->base_seed, paper_runs->base_seed);
  for (const TreatmentPlan& t : today->treatments) {
    const auto same = std::find_if(paper_runs->treatments.begin(), paper_runs->treatments.end(),
                                   [&](const TreatmentPlan& p) { return p.name == t.name; });
    ASSERT_NE(same, paper_runs->treatments.end()) << t.name;
    EXPECT_EQ(same->ribbon.SerializeAsString(), t.ribbon.SerializeAsString()) << t.name;
    EXPECT_EQ(same->simulation.SerializeAsString(), t.simulation.SerializeAsString()) << t.name;
    EXPECT_LE(t.runs, same->runs);
  }
  // Every treatment the claims declare is in one of the two sweeps, under its settings.
  SweepPlan both = *today;
  for (const TreatmentPlan& t : factorial->treatments) both.treatments.push_back(t);
  const pb::ClaimsReport checked = CheckClaims(*claims, both, RunsOfEach(both, 2, 60));
  int testable_today = 0;
  for (const pb::ClaimResult& c : checked.claims()) {
    for (const std::string& missing : c.missing()) {
      // Only rescores, which no report of two fake runs has.
      EXPECT_THAT(missing, HasSubstr("no rescore")) << c.id();
    }
  }
  const pb::ClaimsReport today_only = CheckClaims(*claims, *today, RunsOfEach(*today, 2, 60));
  for (const pb::ClaimResult& c : today_only.claims()) {
    bool needs_factorial = false;
    for (const std::string& missing : c.missing()) {
      needs_factorial |= missing.find("no rescore") == std::string::npos;
    }
    testable_today += needs_factorial ? 0 : 1;
  }
  EXPECT_EQ(testable_today, 2);  // The checks: held-travel-today and seeds-today.
}

}  // namespace
}  // namespace ribo
