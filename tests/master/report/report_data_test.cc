// The report's numbers from hand-made checkpoints, and the figure scripts that carry them.
#include "master/report/report_data.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <utility>

#include "common/cppn/network.h"
#include "common/proto/convert.h"
#include "common/ribbon/seed_genome.h"
#include "common/ribbon/self_avoiding.h"
#include "master/report/figures.h"
#include "master/report/report_page.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr char kSweep[] = R"(name: "r"
generations: 2
runs_per_treatment: 2
treatment { name: "on" ribbon { segments: 60 motor_spacing: 30 } }
treatment { name: "off" ribbon { segments: 60 motor_spacing: 30 collision_mode: COLLISIONS_OFF } }
treatment { name: "var" ribbon { variable { min_segments: 60 max_segments: 120 } motor_spacing: 30 } }
)";

pb::RunCheckpoint Checkpoint(std::uint32_t treatment_run, std::vector<double> best_per_generation,
                             std::uint32_t segments) {
  pb::RunCheckpoint c;
  c.set_run(treatment_run);
  c.set_finished(true);
  double best = 0;
  for (std::size_t g = 0; g < best_per_generation.size(); ++g) {
    pb::GenerationRecord* r = c.add_generations();
    r->set_generation(static_cast<std::uint32_t>(g));
    r->set_evaluations(10 * (g + 1));
    r->set_best_fitness(best_per_generation[g]);
    best = std::max(best, best_per_generation[g]);
  }
  c.set_best_fitness(best);
  c.set_best_segments(segments);
  c.set_best_motors(segments / 30 - 1);
  std::string pattern(segments, '.');
  pattern[5] = 'U';
  c.set_best_fold_pattern(pattern);
  return c;
}

class ReportDataTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto plan = ParseSweep(kSweep, "r.txtpb");
    ASSERT_TRUE(plan.ok()) << plan.error();
    plan_ = *plan;
    // Runs are numbered treatment by treatment: 0, 1 "on"; 2, 3 "off"; 4, 5 "var".
    checkpoints_[0] = Checkpoint(0, {3, 2}, 60);  // Best so far: 3, 3.
    checkpoints_[1] = Checkpoint(1, {1, 5}, 60);  // 1, 5.
    checkpoints_[2] = Checkpoint(0, {6, 7}, 60);
    checkpoints_[3] = Checkpoint(1, {8, 9}, 60);
    checkpoints_[4] = Checkpoint(0, {2, 4}, 60);
    checkpoints_[5] = Checkpoint(1, {2, 4}, 120);
  }
  SweepPlan plan_;
  std::map<std::uint32_t, pb::RunCheckpoint> checkpoints_;
};

TEST_F(ReportDataTest, FinalBestCurvesAndLengths) {
  const pb::Report report = BuildReport(plan_, checkpoints_);
  ASSERT_EQ(report.treatments_size(), 3);
  const pb::TreatmentResult& on = report.treatments(0);
  EXPECT_EQ(on.motors(), 1u);
  EXPECT_TRUE(on.collisions());
  EXPECT_EQ(on.final_best().n(), 2u);
  EXPECT_DOUBLE_EQ(on.final_best().mean(), 4.0);  // Runs end at 3 and 5.
  EXPECT_DOUBLE_EQ(on.final_best().sd(), std::sqrt(2.0));
  ASSERT_EQ(on.curve().mean_size(), 2);
  EXPECT_DOUBLE_EQ(on.curve().mean(0), 2.0);  // Best so far (3 + 1) / 2.
  EXPECT_DOUBLE_EQ(on.curve().mean(1), 4.0);  // (3 + 5) / 2: the first run's 2 does not count.
  EXPECT_DOUBLE_EQ(on.curve().evaluations(1), 20.0);
  EXPECT_EQ(on.runs(0).best_robot().segments(), 60u);
  EXPECT_EQ(on.runs(0).best_robot().motor_size(), 1);

  const pb::TreatmentResult& var = report.treatments(2);
  EXPECT_TRUE(var.variable_length());
  ASSERT_EQ(var.lengths_size(), 2);
  EXPECT_EQ(var.lengths(0).segments(), 60u);
  EXPECT_EQ(var.lengths(0).runs(), 1u);
  EXPECT_EQ(var.lengths(1).segments(), 120u);
  EXPECT_TRUE(report.treatments(0).lengths().empty());
}

TEST_F(ReportDataTest, PairwiseTestsContrastsAndTheReplayedRobot) {
  const pb::Report report = BuildReport(plan_, checkpoints_);
  ASSERT_EQ(report.comparisons_size(), 3);
  const pb::Comparison& c = report.comparisons(0);
  EXPECT_EQ(c.first(), "on");
  EXPECT_EQ(c.second(), "off");
  EXPECT_DOUBLE_EQ(c.difference_of_means(), 4.0 - 8.0);
  EXPECT_TRUE(c.testable());
  EXPECT_LT(c.student_t(), 0.0);
  EXPECT_GT(c.welch_p(), 0.0);
  // Beside the t-tests: the interval around the difference, the rank test and A12.
  ASSERT_TRUE(c.has_ci_low() && c.has_ci_high());
  EXPECT_LT(c.ci_low(), -4.0);
  EXPECT_GT(c.ci_high(), -4.0);
  ASSERT_TRUE(c.has_mann_whitney_p() && c.has_a12());
  EXPECT_GT(c.mann_whitney_p(), 0.0);
  EXPECT_LE(c.mann_whitney_p(), 1.0);
  EXPECT_LT(c.a12(), 0.5);  // "on" below "off".
  // "on" and "var" have the same mean: t = 0, p = 1.
  EXPECT_EQ(report.comparisons(1).second(), "var");
  EXPECT_DOUBLE_EQ(report.comparisons(1).student_t(), 0.0);
  EXPECT_DOUBLE_EQ(report.comparisons(1).student_p(), 1.0);
  ASSERT_EQ(report.collision_contrasts_size(), 1);
  EXPECT_EQ(report.collision_contrasts(0).collisions_on(), "on");
  EXPECT_EQ(report.collision_contrasts(0).collisions_off(), "off");
  // The replay's robot is the best that could be built: "off" (9) passes through itself, so
  // "on"'s run 1 (5), above "var"'s 4.
  EXPECT_EQ(report.replay_treatment(), "on");
  EXPECT_EQ(report.replay_run(), 1u);
}

TEST(ReportData, OnlyTreatmentsThatDifferInTheCollisionRuleAloneArePaired) {
  // "off-sine" has the ribbon of "on" without collisions, but another drive: not Fig. 7's pair.
  Result<SweepPlan> plan = ParseSweep(R"(name: "pairs"
generations: 1
runs_per_treatment: 1
treatment { name: "on" ribbon { segments: 60 motor_spacing: 30 } }
treatment { name: "off-sine" ribbon { segments: 60 motor_spacing: 30 collision_mode: COLLISIONS_OFF }
            simulation { drive: VELOCITY_SINE } }
treatment { name: "off" ribbon { segments: 60 motor_spacing: 30 collision_mode: COLLISIONS_OFF } }
)",
                                      "pairs.txtpb");
  ASSERT_TRUE(plan.ok()) << plan.error();
  const pb::Report report = BuildReport(*plan, {});
  ASSERT_EQ(report.collision_contrasts_size(), 1);
  EXPECT_EQ(report.collision_contrasts(0).collisions_on(), "on");
  EXPECT_EQ(report.collision_contrasts(0).collisions_off(), "off");
}

TEST_F(ReportDataTest, RunsWithoutCheckpointsAreLeftOut) {
  checkpoints_.erase(1);
  const pb::Report report = BuildReport(plan_, checkpoints_);
  EXPECT_EQ(report.treatments(0).runs_size(), 1);
  EXPECT_EQ(report.treatments(0).runs_planned(), 2u);
  EXPECT_FALSE(report.comparisons(0).testable());
}

TEST_F(ReportDataTest, TheFirstViableGenerationAndTheBestSoFarPerGeneration) {
  checkpoints_[0] = Checkpoint(0, {0, 0, 2, 1}, 60);
  checkpoints_[1] = Checkpoint(1, {0, 0}, 60);
  checkpoints_[1].mutable_generations(1)->set_fold_collision_share(0.25);
  const pb::Report report = BuildReport(plan_, checkpoints_);
  const pb::RunResult& viable = report.treatments(0).runs(0);
  EXPECT_EQ(viable.first_viable_generation(), 2u);
  EXPECT_THAT(viable.best_so_far(), ::testing::ElementsAre(0, 0, 2, 2));
  EXPECT_EQ(viable.best_segments_so_far_size(), 4);
  const pb::RunResult& stuck = report.treatments(0).runs(1);
  EXPECT_FALSE(stuck.has_first_viable_generation());
  EXPECT_THAT(stuck.fold_collision_share(), ::testing::ElementsAre(0, 0.25));
}

TEST_F(ReportDataTest, FigureScriptsCarryTheNumbers) {
  const pb::Report report = BuildReport(plan_, checkpoints_);
  const std::vector<FigureScript> charts = ChartScripts(report);
  ASSERT_EQ(charts.size(), 4u);  // Fig. 5, Fig. 6, collisions, lengths.
  EXPECT_EQ(charts[0].name, "fig5-final-best");
  // Fig. 5: one bar a treatment at x = 1, 3, 5 (a gap between the three length groups), in the
  // block of its spacing, the motors above it; the group names above the groups.
  // The error bars are 95% CIs of the mean: t(0.975, 1) sd / sqrt(2) for two runs of sd sqrt(2).
  EXPECT_THAT(charts[0].script,
              HasSubstr("$x30 << EOD\n1 4 12.7062 \"1 motor\"\n3 8 12.7062 \"1 motor\"\n"));
  EXPECT_THAT(charts[0].script, HasSubstr("title 'mean and 95% CI over n = 2 runs'"));
  EXPECT_THAT(charts[0].script, HasSubstr("5 4 0 \"\"\nEOD\n"));  // No motor count.
  EXPECT_THAT(charts[0].script, HasSubstr("('on' 1, 'off' 3, 'var' 5)"));
  EXPECT_THAT(charts[0].script, HasSubstr("set label '60 segments' at 1, graph"));
  EXPECT_THAT(charts[0].script, HasSubstr("set label '60 segments, collisions off' at 3, graph"));
  EXPECT_THAT(charts[0].script, HasSubstr("set label 'variable length' at 5, graph"));
  EXPECT_THAT(charts[0].script, HasSubstr("title 'a motor every 30 segments'"));
  EXPECT_EQ(charts[0].script.find("$paper"), std::string::npos);  // No claims, no paper points.
  EXPECT_THAT(charts[0].script, HasSubstr("set output 'fig5-final-best.svg'"));
  // One gnuplot process renders them all: each starts from the defaults, or Fig. 5's labels
  // and tics would be drawn on Fig. 6.
  for (const FigureScript& chart : charts)
    EXPECT_TRUE(chart.script.starts_with("reset\n")) << chart.name;
  // Room for the rotated labels, the longest "off" of 3 characters.
  EXPECT_THAT(charts[0].script, HasSubstr("set bmargin 3\nset rmargin 4\n"));
  EXPECT_THAT(charts[2].script, HasSubstr("\"on / off\" 4 12.7062 8 12.7062"));
  EXPECT_THAT(charts[2].script, HasSubstr("title 'collisions on (n = 2 runs)'"));
  EXPECT_THAT(charts[3].script, HasSubstr("120 1"));
  const FigureScript robot =
      RobotScript(report.treatments(0).runs(0).best_robot(), "robot", "robot", 60, 300, 200);
  // Six faces of four corners per segment, and a motor block.
  EXPECT_GT(std::count(robot.script.begin(), robot.script.end(), '\n'), 60 * 6 * 5);
  EXPECT_THAT(robot.script, HasSubstr("fc rgb '#d62728'"));
}

TEST(ReportFigures, LinesBeyondGnuplotsEightColoursAreDashed) {
  pb::Report report;
  for (int i = 0; i < 10; ++i) {
    pb::TreatmentResult& t = *report.add_treatments();
    t.set_name("t" + std::to_string(i));
    t.mutable_curve()->add_evaluations(100);
    t.mutable_curve()->add_mean(1.0);
    t.mutable_curve()->add_sd(0.0);
  }
  const std::string curves = ChartScripts(report)[1].script;
  // The eighth line has gnuplot's last colour; the ninth and tenth its first two, dashed.
  EXPECT_THAT(curves, HasSubstr("lw 2 lc 8 title 't7 (0 motors)'"));
  EXPECT_THAT(curves, HasSubstr("lw 2 lc 1 dt 2 title 't8 (0 motors)'"));
  EXPECT_THAT(curves, HasSubstr("lw 2 lc 2 dt 2 title 't9 (0 motors)'"));
}

// One segment, 0.5 x 0.4 x 0.1 m, its lowest face at z = `bottom`.
pb::FoldedRobot OneSegment(double bottom) {
  pb::FoldedRobot robot;
  robot.set_segments(1);
  pb::SegmentPlacement& s = *robot.add_segment();
  s.mutable_center()->set_z(bottom + 0.05);
  s.mutable_half_extents_m()->set_x(0.25);
  s.mutable_half_extents_m()->set_y(0.2);
  s.mutable_half_extents_m()->set_z(0.05);
  s.mutable_feed_axis()->set_x(1);
  s.mutable_width_axis()->set_y(1);
  s.mutable_normal_axis()->set_z(1);
  return robot;
}

// The z of every point of a script's data block NAME.
std::vector<double> Heights(const std::string& script, const std::string& name) {
  const std::size_t begin = script.find(name + " << EOD\n");
  if (begin == std::string::npos) return {};
  std::istringstream lines(script.substr(begin, script.find("\nEOD\n", begin) - begin));
  std::vector<double> z;
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line)) {
    double x = 0;
    double y = 0;
    double h = 0;
    if (std::istringstream(line) >> x >> y >> h) z.push_back(h);
  }
  return z;
}

TEST(RobotDrawing, ShowsTheGroundItWalksOnTouchingItsLowestPoint) {
  const pb::FoldedRobot robot = OneSegment(1.0);
  EXPECT_THAT(RobotScript(robot, "r", "r", 1, 300, 200).script, Not(HasSubstr("$ground")));
  const Terrain flat{TerrainConfig{}};
  EXPECT_THAT(RobotScript(robot, "r", "r", 1, 300, 200, &flat).script, Not(HasSubstr("$ground")));

  TerrainConfig stairs;
  stairs.kind = TerrainKind::kSteps;
  stairs.step_rise_m = 0.3;
  stairs.step_tread_m = 2;
  const Terrain steps(stairs);
  const std::string drawn = RobotScript(robot, "r", "r", 1, 300, 200, &steps).script;
  EXPECT_THAT(drawn, HasSubstr("splot $ground with polygons fc rgb '#b9a98f', $segments"));
  // Before the first riser the plane meets the robot's bottom; the first two steps stand ahead,
  // from the plane to their tops.
  std::vector<double> z = Heights(drawn, "$ground");
  std::sort(z.begin(), z.end());
  z.erase(
      std::unique(z.begin(), z.end(), [](double a, double b) { return std::abs(a - b) < 1e-9; }),
      z.end());
  ASSERT_EQ(z.size(), 3u);
  EXPECT_NEAR(z[0], 1.0, 1e-9);
  EXPECT_NEAR(z[1], 1.3, 1e-9);
  EXPECT_NEAR(z[2], 1.6, 1e-9);

  TerrainConfig bumps;
  bumps.kind = TerrainKind::kRough;
  bumps.rough_amplitude_m = 0.2;
  const Terrain rough(bumps);
  const std::vector<double> heights =
      Heights(RobotScript(robot, "r", "r", 1, 300, 200, &rough).script, "$ground");
  // Cells of 0.5 m over the footprint and a metre around: 2.5 m x 2.4 m, about 5 x 5 cells.
  EXPECT_GE(heights.size(), 4u * 20);
  const auto [low, high] = std::minmax_element(heights.begin(), heights.end());
  EXPECT_LT(*low, 1.0);  // The ground dips below the robot around it,
  EXPECT_LE(*high, 1.0 + 0.2);
  EXPECT_GE(*high, 1.0 - 1e-9);  // and its highest point under the robot is the robot's bottom.
}

TEST_F(ReportDataTest, ClaimsWithThePapersFiguresGetAChartBesideThisSweeps) {
  pb::Report report = BuildReport(plan_, checkpoints_);
  EXPECT_EQ(ChartScripts(report).size(), 4u);
  pb::ClaimsReport& claims = *report.mutable_claims();
  claims.add_claims()->add_treatments()->set_id("without");
  EXPECT_EQ(ChartScripts(report).size(), 5u);  // The budget chart, no paper chart.
  // The paper's figures of a treatment this sweep lacks, alone: gnuplot would refuse a series of
  // this sweep's without a valid point.
  pb::ClaimTreatmentResult* alone = claims.add_paper_figures();
  alone->set_id("300x10");
  alone->mutable_paper()->set_mean(9.0);
  alone->mutable_paper()->set_sd(1.0);
  EXPECT_THAT(ChartScripts(report)[3].script,
              HasSubstr("plot $paper using 4:5:xtic(1) title 'the paper'"));
  claims.clear_paper_figures();
  pb::ClaimTreatmentResult* swept = claims.add_paper_figures();
  swept->set_id("150x10");
  swept->set_treatment("off");  // The sweep's treatment it matched.
  swept->mutable_final_best()->set_mean(11.19);
  swept->mutable_final_best()->set_sd(5.2);
  swept->mutable_paper()->set_mean(24.33);
  swept->mutable_paper()->set_sd(3.79);
  swept->mutable_paper()->set_n(40);
  pb::ClaimTreatmentResult* unswept = claims.add_paper_figures();  // No such treatment here.
  unswept->set_id("150x30");
  unswept->mutable_paper()->set_mean(17.28);
  unswept->mutable_paper()->set_sd(2.74);
  const std::vector<FigureScript> charts = ChartScripts(report);
  ASSERT_EQ(charts.size(), 6u);
  EXPECT_EQ(charts[3].name, "claims-paper");
  EXPECT_THAT(charts[3].script, HasSubstr("\"150x10\" 11.19 5.2 24.33 3.79\n"
                                          "\"150x30\" NaN NaN 17.28 2.74\nEOD\n"));
  EXPECT_EQ(charts[3].script.find("without"), std::string::npos);
  // Fig. 5 draws the paper's value beside the bar of the treatment the figures matched, as a
  // 95% CI of its mean from the paper's sd and 40 runs; the unmatched one has no bar.
  EXPECT_THAT(charts[0].script, HasSubstr("$paper << EOD\n3.38 24.33 1.2121\nEOD\n"));
}

TEST(ReportData, TheFoldingFramesMarkWhereSelfAvoidingFoldingChangedAFold) {
  Result<SweepPlan> plan = ParseSweep(R"(name: "sa"
generations: 1
runs_per_treatment: 1
treatment { name: "sa" ribbon { segments: 60 motor_spacing: 10 folding: SELF_AVOIDING } }
)",
                                      "sa.txtpb");
  ASSERT_TRUE(plan.ok()) << plan.error();
  // Up at every position: the ribbon coils into itself, so the printer must change folds.
  Genome genome = RibbonSeedGenome(false, 0.0);
  genome.connections[1].weight = 1.0;  // bias -> ud.
  Result<Network> network = Network::Compile(genome);
  ASSERT_TRUE(network.ok());
  std::vector<Fallback> fallbacks;
  const TreatmentPlan& treatment = plan->treatments[0];
  const FoldPattern pattern =
      DesignFolds(network.value(), treatment.layout, treatment.folding, &fallbacks);
  ASSERT_FALSE(fallbacks.empty());
  std::map<std::uint32_t, pb::RunCheckpoint> checkpoints;
  checkpoints[0] = Checkpoint(0, {4}, 60);
  checkpoints[0].set_best_fold_pattern(FormatFoldPattern(pattern));
  *checkpoints[0].mutable_best_genome() = GenomeToProto(genome);

  const pb::Report report = BuildReport(*plan, checkpoints);
  const pb::FoldedRobot& robot = report.treatments(0).runs(0).best_robot();
  ASSERT_EQ(robot.fallback_size(), static_cast<int>(fallbacks.size()));
  EXPECT_EQ(robot.fallback(0).position(), fallbacks[0].position);
  const FigureScript frames = FoldingScript(robot, "folding", 5);
  EXPECT_THAT(frames.script, HasSubstr(std::to_string(fallbacks.size()) + " folds changed'"));
  EXPECT_THAT(frames.script, HasSubstr("$fallbacks5 with polygons fc rgb '#ff9f1c'"));
  EXPECT_THAT(frames.title, HasSubstr("orange"));

  // A best pattern the genome does not design (another robot's) gets no marks.
  checkpoints[0].set_best_fold_pattern(std::string(60, '.'));
  EXPECT_EQ(BuildReport(*plan, checkpoints).treatments(0).runs(0).best_robot().fallback_size(), 0);
}

TEST(ReportPage, EscapesAndLinksTheParts) {
  pb::Report report;
  report.set_sweep_name("<b>&");
  PageParts parts;
  parts.chart_svgs["fig5-final-best"] = "<?xml version=\"1.0\"?>\n<svg id=\"x\"></svg>";
  parts.trajectory_json = R"({"a":"</script>"})";
  const std::string html = RenderPage(report, parts);
  EXPECT_THAT(html, HasSubstr("&lt;b&gt;&amp;"));
  EXPECT_THAT(html, HasSubstr("<figure class=\"chart\" id=\"figure-fig5-final-best\" "
                              "data-figure=\"fig5-final-best\"><svg"));
  EXPECT_THAT(html, ::testing::Not(HasSubstr("<?xml")));
  EXPECT_THAT(html, HasSubstr(R"({"a":"<\/script>"})"));
}

TEST(ReportPage, ASweepNotDoneSaysSoFirst) {
  pb::Report report;
  report.set_generations(3);
  pb::TreatmentResult* t = report.add_treatments();
  t->set_name("a");
  t->set_runs_planned(3);
  pb::RunResult* done = t->add_runs();
  done->set_finished(true);
  for (double b : {1.0, 2.0, 3.0}) done->add_best_so_far(b);
  t->add_runs()->add_best_so_far(1.0);  // One generation of the second run; the third not begun.
  EXPECT_EQ(InProgress(report),
            "in progress: 4 of 9 run-generations written, 1 of 3 runs finished");
  EXPECT_THAT(RenderPage(report, {}),
              HasSubstr("<p class=\"in-progress\">In progress: 4 of 9 run-generations written"));
  t->mutable_runs(1)->set_finished(true);
  pb::RunResult* third = t->add_runs();
  third->set_finished(true);
  EXPECT_EQ(InProgress(report), std::nullopt);
  EXPECT_THAT(RenderPage(report, {}), ::testing::Not(HasSubstr("<p class=\"in-progress\">")));
}

TEST(ReportPage, TheFirstLineGivesTheBestTheBudgetAndTheClaimsChecked) {
  pb::Report report;
  report.set_generations(15);
  for (const auto& [name, mean] :
       {std::pair<const char*, double>{"60x30", 9.5}, {"60x10", 11.68}}) {
    pb::TreatmentResult* t = report.add_treatments();
    t->set_name(name);
    t->set_population_size(30);
    t->set_runs_planned(4);
    t->add_runs();
    t->mutable_final_best()->set_n(4);
    t->mutable_final_best()->set_mean(mean);
  }
  report.add_treatments()->set_name("not begun");  // No run: no sample, never the best.
  const auto summary = [&] {
    const std::string html = RenderPage(report, {});
    const std::size_t at = html.find("<p class=\"summary\">");
    return at == std::string::npos ? std::string() : html.substr(at, html.find("</p>", at) - at);
  };
  EXPECT_THAT(summary(), HasSubstr("Best: 60x10, 11.68 m (mean final best of 4 runs). Budget: 15 "
                                   "generations of 0-30 robots, 0-4 runs a treatment."));
  report.mutable_treatments()->RemoveLast();
  EXPECT_THAT(summary(), HasSubstr("15 generations of 30 robots, 4 runs a treatment."));
  EXPECT_THAT(summary(), Not(HasSubstr("Claims")));

  pb::ClaimsReport* claims = report.mutable_claims();
  claims->set_paper_budget("500 generations of 100 robots, 40 runs a treatment");
  claims->set_complete_sweep("deploy/sweeps/repro.txtpb");
  for (const pb::ClaimVerdict verdict :
       {pb::HOLDS, pb::NOT_IN_SWEEP, pb::NOT_SIGNIFICANT, pb::HOLDS})
    claims->add_claims()->mutable_final()->set_verdict(verdict);
  EXPECT_THAT(summary(),
              HasSubstr("4 runs a treatment; the paper's: 500 generations of 100 robots, 40 runs a "
                        "treatment. Claims: 3 of 4 checked (2 holds, 1 not significant); "
                        "deploy/sweeps/repro.txtpb checks them all."));
  claims->mutable_claims(1)->mutable_final()->set_verdict(pb::CONTRADICTED);
  EXPECT_THAT(summary(), HasSubstr("Claims: 4 of 4 checked (1 contradicted, 2 holds, 1 not "
                                   "significant)."));
}

TEST_F(ReportDataTest, TheReplayAndTheFoldingNameTheirRobotAndItsFitness) {
  const pb::Report report = BuildReport(plan_, checkpoints_);
  PageParts parts;
  parts.trajectory_json = "{}";
  parts.folding_image = "figures/fig9-folding.svg";
  const std::string html = RenderPage(report, parts);
  EXPECT_THAT(html, HasSubstr("<h2>Replay: on, run 1: fitness 5.00 m</h2>"));
  EXPECT_THAT(html, HasSubstr("<h3>Folding, segment by segment: on, run 1: fitness 5.00 m</h3>"));
}

TEST_F(ReportDataTest, WithoutATreatmentUnderTheCollisionRuleTheReplayIsTheBestOfAll) {
  std::map<std::uint32_t, pb::RunCheckpoint> off_only = {{2, checkpoints_[2]},
                                                         {3, checkpoints_[3]}};
  const pb::Report report = BuildReport(plan_, off_only);
  EXPECT_EQ(report.replay_treatment(), "off");
  EXPECT_EQ(report.replay_run(), 1u);
}

TEST(ReportPage, ATestAgainstASampleWithoutSpreadIsMarkedNotMeaningful) {
  pb::Report report;
  for (const auto& [name, sd] : {std::pair<const char*, double>{"walks", 2.0}, {"zeros", 0.0}}) {
    pb::TreatmentResult* t = report.add_treatments();
    t->set_name(name);
    t->mutable_final_best()->set_n(4);
    t->mutable_final_best()->set_mean(sd > 0 ? 10.0 : 0.0);
    t->mutable_final_best()->set_sd(sd);
  }
  pb::Comparison* c = report.add_comparisons();
  c->set_first("walks");
  c->set_second("zeros");
  c->set_difference_of_means(10.0);
  c->set_testable(true);
  c->set_student_p(1e-6);
  c->set_welch_p(1e-3);
  const std::string html = RenderPage(report, {});
  const std::size_t row = html.find("<tr class=\"not-meaningful\"><td>walks</td><td>zeros</td>");
  ASSERT_NE(row, std::string::npos);
  const std::string line = html.substr(row, html.find("</tr>", row) - row);
  EXPECT_THAT(line, HasSubstr("not meaningful: zeros: all 4 runs scored 0.000 (no spread)"));
  EXPECT_THAT(line, ::testing::Not(HasSubstr("significant")));
}

constexpr char kSearchSweep[] = R"(name: "s"
generations: 2
runs_per_treatment: 2
defaults { ribbon { segments: 60 motor_spacing: 30 } }
treatment { name: "paper" }
treatment { name: "grid" neat { search: MAP_ELITES map_elites { height_bins: 2 fold_bins: 3 } } }
treatment { name: "novel" neat { search: NOVELTY graded_rejection: true } }
)";

// A run of a search mode: its records with the archive's figures, and for MAP-Elites its grid.
pb::RunCheckpoint SearchCheckpoint(std::uint32_t run, std::vector<double> best,
                                   const std::vector<std::pair<std::uint32_t, double>>& elites) {
  pb::RunCheckpoint c = Checkpoint(run, std::move(best), 60);
  for (int g = 0; g < c.generations_size(); ++g) {
    c.mutable_generations(g)->set_archive_size(static_cast<std::uint32_t>(elites.size() + g));
    c.mutable_generations(g)->set_coverage(0.1 * (g + 1));
    c.mutable_generations(g)->set_qd_score(2.0 * (g + 1));
  }
  const Genome seed = RibbonSeedGenome(false, 0.5);
  for (const auto& [cell, fitness] : elites) {
    pb::Elite* elite = c.mutable_neat()->add_elites();
    elite->set_cell(cell);
    elite->set_fitness(fitness);
    elite->set_objective(fitness);
    elite->add_niche(0.25 * cell);
    elite->add_niche(0.5);
    GenomeToProto(seed, elite->mutable_genome());
  }
  return c;
}

TEST(ReportSearch, MapsTheBestEliteOfEachCellAndChartsTheArchives) {
  auto plan = ParseSweep(kSearchSweep, "s.txtpb");
  ASSERT_TRUE(plan.ok()) << plan.error();
  std::map<std::uint32_t, pb::RunCheckpoint> checkpoints;
  checkpoints[0] = Checkpoint(0, {0, 0}, 60);  // The paper's search, never viable.
  checkpoints[1] = Checkpoint(1, {0, 2}, 60);
  checkpoints[2] = SearchCheckpoint(0, {1, 3}, {{0, 1.0}, {4, 3.0}});
  checkpoints[3] = SearchCheckpoint(1, {0, 2}, {{0, 2.0}, {5, 0.5}});
  checkpoints[4] = SearchCheckpoint(0, {0, 1}, {});
  checkpoints[5] = SearchCheckpoint(1, {0, 0}, {});
  const pb::Report report = BuildReport(*plan, checkpoints);

  const pb::TreatmentResult& paper = report.treatments(0);
  EXPECT_FALSE(paper.has_search());
  EXPECT_EQ(paper.runs_never_viable(), 1u);
  EXPECT_TRUE(paper.runs(0).archive_size().empty());

  const pb::SearchResult& grid = report.treatments(1).search();
  EXPECT_EQ(grid.mode(), "MAP-Elites");
  EXPECT_EQ(grid.height_bins(), 2u);
  EXPECT_EQ(grid.fold_bins(), 3u);
  ASSERT_EQ(grid.grid_size(), 3);  // Cells 0, 4 and 5; cell 0 from run 1, the better.
  EXPECT_EQ(grid.grid(0).fitness(), 2.0);
  EXPECT_EQ(grid.grid(0).run(), 1u);
  EXPECT_EQ(grid.grid(1).height_bin(), 1u);
  EXPECT_EQ(grid.grid(1).fold_bin(), 1u);
  EXPECT_EQ(grid.grid(1).height_ratio(), 1.0);
  EXPECT_TRUE(grid.grid(1).has_robot());
  EXPECT_EQ(grid.grid(1).robot().segments(), 60u);
  EXPECT_DOUBLE_EQ(grid.final_coverage().mean(), 0.2);
  EXPECT_DOUBLE_EQ(grid.final_qd_score().mean(), 4.0);
  EXPECT_DOUBLE_EQ(grid.final_archive_size().mean(), 3.0);
  EXPECT_THAT(report.treatments(1).runs(0).coverage(), ::testing::ElementsAre(0.1, 0.2));

  const pb::SearchResult& novel = report.treatments(2).search();
  EXPECT_EQ(novel.mode(), "novelty");
  EXPECT_TRUE(novel.graded_rejection());
  EXPECT_EQ(novel.grid_size(), 0);
  EXPECT_FALSE(novel.has_final_coverage());
  EXPECT_THAT(report.treatments(2).runs(1).archive_size(), ::testing::ElementsAre(0, 1));
  EXPECT_EQ(report.treatments(2).runs_never_viable(), 1u);

  std::vector<std::string> names;
  for (const FigureScript& script : ChartScripts(report)) names.push_back(script.name);
  EXPECT_THAT(names, ::testing::IsSupersetOf(
                         {"search-archive", "map-elites-coverage", "map-elites-qd-score"}));
  const std::vector<FigureScript> search = SearchScripts(report);
  ASSERT_EQ(search.size(), 3u);
  EXPECT_THAT(search[0].script, HasSubstr("novel"));       // Novelty and MAP-Elites lines.
  EXPECT_THAT(search[1].script, Not(HasSubstr("novel")));  // Coverage: MAP-Elites only.
  EXPECT_THAT(search[1].script, HasSubstr("1 0.2"));       // Generation 1's mean coverage.
  // Counts start the axis at 0; the QD-score, a sum of fitness, may lie below it and is not cut.
  EXPECT_THAT(search[1].script, HasSubstr("set yrange [0:*]"));
  EXPECT_THAT(search[2].script, HasSubstr("set yrange [*:*]"));

  PageParts parts;
  const std::string html = RenderPage(report, parts);
  EXPECT_THAT(html, HasSubstr("<section id=\"search\">"));
  EXPECT_THAT(html, HasSubstr("<table class=\"heat-map\" data-treatment=\"grid\">"));
  EXPECT_THAT(html, HasSubstr("href=\"gallery/" + GridCellName("grid", 1, 2) + ".svg\""));
  EXPECT_THAT(html, HasSubstr("3 of 6 cells filled"));
  // The paper's search alone has no such section.
  pb::Report paper_only;
  *paper_only.add_treatments() = paper;
  EXPECT_THAT(RenderPage(paper_only, parts), Not(HasSubstr("id=\"search\"")));
}

}  // namespace
}  // namespace ribo

namespace ribo {
namespace {

TEST(ReportFigures, ABarOfZerosSaysWhy) {
  // Three treatments: one walks, one whose every robot the fold check rejected, one whose
  // robots were let through and scored 0.
  pb::Report report;
  const auto add = [&](const std::string& name, double best, double share) {
    pb::TreatmentResult& t = *report.add_treatments();
    t.set_name(name);
    t.set_segments(60);
    t.set_motor_spacing(10);
    for (int r = 0; r < 2; ++r) {
      pb::RunResult& run = *t.add_runs();
      run.set_final_best_fitness(best);
      run.add_fold_collision_share(share);
      run.add_fold_collision_share(share);
    }
    t.mutable_final_best()->set_n(2);
    t.mutable_final_best()->set_mean(best);
  };
  add("walks", 3.0, 0.5);
  add("rejected", 0.0, 1.0);
  add("still", 0.0, 0.9);
  const std::string fig5 = ChartScripts(report)[0].script;
  EXPECT_THAT(fig5, HasSubstr("set label 'every run 0: the fold check rejected every robot' at "
                              "first 2, graph 0.03 rotate by 90"));
  EXPECT_THAT(fig5, HasSubstr("set label 'every run 0' at first 3, graph 0.03 rotate by 90"));
  EXPECT_EQ(fig5.find("at first 1, graph 0.03"), std::string::npos);
}

}  // namespace
}  // namespace ribo
