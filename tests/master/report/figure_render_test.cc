// Figures rendered by gnuplot: robot drawings fit their canvas and fill it, whatever the robot's
// shape, and charts render whatever data the sweep has.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "master/report/figures.h"
#include "master/report/report_data.h"
#include "master/sweep/sweep_plan.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
namespace fs = std::filesystem;

struct Extent {
  double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
};

// The extent of every polygon gnuplot drew for `script` (its output NAME.svg).
Extent Rendered(const FigureScript& figure) {
  const fs::path dir = fs::temp_directory_path() / ("ribo-drawing-" + figure.name);
  fs::create_directories(dir);
  std::ofstream(dir / "figure.gp") << figure.script;
  const std::string command = "cd '" + dir.string() + "' && gnuplot figure.gp 2> gnuplot.log";
  EXPECT_EQ(std::system(command.c_str()), 0) << "gnuplot failed: see " << dir;
  std::ifstream svg(dir / (figure.name + ".svg"));
  std::stringstream text;
  text << svg.rdbuf();
  Extent e;
  const std::string s = text.str();
  const std::regex polygon("<polygon[^>]*points = '([^']*)'");
  const std::regex point("([-0-9.]+),([-0-9.]+)");
  for (std::sregex_iterator p(s.begin(), s.end(), polygon), end; p != end; ++p) {
    const std::string points = (*p)[1];
    for (std::sregex_iterator q(points.begin(), points.end(), point); q != end; ++q) {
      const double x = std::stod((*q)[1]);
      const double y = std::stod((*q)[2]);
      e.min_x = std::min(e.min_x, x);
      e.max_x = std::max(e.max_x, x);
      e.min_y = std::min(e.min_y, y);
      e.max_y = std::max(e.max_y, y);
    }
  }
  fs::remove_all(dir);
  return e;
}

// Whether gnuplot renders `figure` without an error.
bool Renders(const FigureScript& figure) {
  const fs::path dir = fs::temp_directory_path() / ("ribo-chart-" + figure.name);
  fs::create_directories(dir);
  std::ofstream(dir / "figure.gp") << figure.script;
  const std::string command = "cd '" + dir.string() + "' && gnuplot figure.gp 2> gnuplot.log";
  const bool rendered =
      std::system(command.c_str()) == 0 && fs::file_size(dir / (figure.name + ".svg")) > 0;
  fs::remove_all(dir);
  return rendered;
}

TEST(FigureRender, ThePaperChartRendersWithAndWithoutTreatmentsOfThisSweep) {
  pb::Report report;
  pb::ClaimsReport& claims = *report.mutable_claims();
  for (const auto& [id, mean] :
       {std::pair<const char*, double>{"150x10", 24.33}, {"150x30", 17.28}}) {
    pb::ClaimTreatmentResult* t = claims.add_paper_figures();
    t->set_id(id);
    t->mutable_paper()->set_mean(mean);
    t->mutable_paper()->set_sd(3.0);
  }
  const auto paper_chart = [&] {
    for (const FigureScript& chart : ChartScripts(report)) {
      if (chart.name == "claims-paper") return chart;
    }
    ADD_FAILURE() << "no claims-paper chart";
    return FigureScript{};
  };
  EXPECT_TRUE(Renders(paper_chart())) << "the paper's figures alone";
  claims.mutable_paper_figures(0)->set_treatment("150x10");
  claims.mutable_paper_figures(0)->mutable_final_best()->set_mean(11.0);
  EXPECT_TRUE(Renders(paper_chart())) << "beside one treatment of this sweep";
}

// A run's best robot of `segments` folded as `pattern`.
pb::FoldedRobot Robot(const std::string& pattern) {
  const std::string sweep =
      "name: \"d\"\ngenerations: 1\nruns_per_treatment: 1\ntreatment { name: "
      "\"t\" ribbon { segments: " +
      std::to_string(pattern.size()) + " motor_spacing: 30 } }\n";
  Result<SweepPlan> plan = ParseSweep(sweep, "d.txtpb");
  EXPECT_TRUE(plan.ok()) << plan.error();
  pb::RunCheckpoint c;
  c.set_finished(true);
  c.add_generations()->set_best_fitness(1.0);
  c.set_best_fitness(1.0);
  c.set_best_segments(static_cast<std::uint32_t>(pattern.size()));
  c.set_best_fold_pattern(pattern);
  const pb::Report report = BuildReport(*plan, {{0, c}});
  return report.treatments(0).runs(0).best_robot();
}

TEST(FigureRender, StraightCoiledAndTallRobotsFitTheirCardAndFillIt) {
  const std::string straight(60, '.');
  const std::string coiled = "." + std::string(29, 'U') + "." + std::string(29, 'L');
  // Up a quarter turn, then straight: a tall tower.
  const std::string tall = "..UU" + std::string(26, '.') + std::string(30, '.');
  for (const std::string& pattern : {straight, coiled, tall}) {
    const pb::FoldedRobot robot = Robot(pattern);
    ASSERT_EQ(robot.segment_size(), 60) << pattern;
    const Extent e = Rendered(RobotScript(robot, "card", "", 60, 320, 260, nullptr));
    EXPECT_GE(e.min_x, 0.0) << pattern;
    EXPECT_LE(e.max_x, 320.0) << pattern;
    EXPECT_GE(e.min_y, 0.0) << pattern;
    EXPECT_LE(e.max_y, 260.0) << pattern;
    // Filled: most of the width or of the height, so that a straight robot is no hairline.
    EXPECT_TRUE(e.max_x - e.min_x > 0.75 * 268 || e.max_y - e.min_y > 0.75 * 188)
        << pattern << ": " << e.max_x - e.min_x << " x " << e.max_y - e.min_y;
  }
}

TEST(FigureRender, TheFoldingsPanelsShareOneScale) {
  const FigureScript folding =
      FoldingScript(Robot("." + std::string(29, 'U') + std::string(30, '.')), "folding", 5);
  // One view for all panels, set once before the first.
  std::size_t views = 0;
  for (std::size_t at = folding.script.find("set view 60"); at != std::string::npos;
       at = folding.script.find("set view 60", at + 1))
    ++views;
  EXPECT_EQ(views, 1u);
  EXPECT_LT(folding.script.find("set xrange"), folding.script.find("set multiplot"));
}

}  // namespace
}  // namespace ribo
