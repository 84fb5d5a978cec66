// The printer's instructions, replayed by a turtle written here from their documented meaning
// (not the project's folding code), give the segment poses the project's folding gives.
#include "worker/export/print_sequence.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <sstream>

#include "common/ribbon/geometry.h"
#include "common/util/rng.h"

namespace ribo {
namespace {

using ::testing::HasSubstr;

// The documented meaning of a bend: the feed direction f turns by `degrees` towards +n (up),
// -n (down), +l (left) or -l (right); the axis it turns about stays.
struct Turtle {
  Eigen::Vector3d f = Eigen::Vector3d::UnitX();
  Eigen::Vector3d l = Eigen::Vector3d::UnitY();
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> centers;
  std::vector<Eigen::Vector3d> feeds;

  void Bend(const std::string& towards, double degrees) {
    const double a = degrees * std::numbers::pi / 180.0;
    const Eigen::Vector3d old_f = f;
    if (towards == "up" || towards == "down") {
      const double s = towards == "up" ? 1.0 : -1.0;
      f = std::cos(a) * old_f + s * std::sin(a) * n;
      n = std::cos(a) * n - s * std::sin(a) * old_f;
    } else if (towards == "left" || towards == "right") {
      const double s = towards == "left" ? 1.0 : -1.0;
      f = std::cos(a) * old_f + s * std::sin(a) * l;
      l = std::cos(a) * l - s * std::sin(a) * old_f;
    } else if (towards == "left-crease" || towards == "right-crease") {
      // The documented crease: the frame turns about the diagonal (f + l)/sqrt 2 (left) or
      // (f - l)/sqrt 2 (right) by the angle whose sense takes f towards +n.
      const Eigen::Vector3d k = (f + (towards == "left-crease" ? 1.0 : -1.0) * l).normalized();
      const auto turn = [&](const Eigen::Vector3d& v, double angle) {  // Rodrigues' formula.
        return (std::cos(angle) * v + std::sin(angle) * k.cross(v) +
                (1 - std::cos(angle)) * k.dot(v) * k)
            .eval();
      };
      const double angle = turn(f, a).dot(n) > 0 ? a : -a;
      const Eigen::Vector3d new_l = turn(l, angle);
      const Eigen::Vector3d new_n = turn(n, angle);
      f = turn(f, angle);
      l = new_l;
      n = new_n;
    }
  }
  void Feed(double length) {
    centers.push_back(start + f * (length / 2));
    feeds.push_back(f);
    start += f * length;
  }
};

void ExpectSamePoses(const Turtle& turtle, const FoldedRibbon& ribbon, double scale) {
  ASSERT_EQ(turtle.centers.size(), ribbon.segments.size());
  for (std::size_t i = 0; i < ribbon.segments.size(); ++i) {
    EXPECT_LT((turtle.centers[i] / scale - ribbon.segments[i].center).norm(), 1e-9) << i;
    EXPECT_LT((turtle.feeds[i] - ribbon.segments[i].axes.col(0)).norm(), 1e-9) << i;
  }
}

FoldPattern Pattern(std::uint64_t seed, std::uint32_t segments, std::uint32_t spacing) {
  Rng rng(seed);
  return RandomFoldPattern(rng, segments, spacing, 0.3);
}

class PrintSequenceGeometry : public ::testing::TestWithParam<FoldGeometry> {};

INSTANTIATE_TEST_SUITE_P(BothGeometries, PrintSequenceGeometry,
                         ::testing::Values(FoldGeometry::kPerpendicular,
                                           FoldGeometry::kDiagonalCrease));

RibbonMaterial MaterialOf(FoldGeometry geometry) {
  RibbonMaterial material;
  material.geometry = geometry;
  return material;
}

TEST_P(PrintSequenceGeometry, TheCsvReplayedGivesTheFoldedPoses) {
  FoldingConfig folding;
  folding.geometry = GetParam();
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const FoldPattern pattern = Pattern(seed, 150, 10);
    const std::string csv =
        PrintCsv(PrintSequence(pattern, 10, folding), MaterialOf(folding.geometry));
    std::istringstream lines(csv);
    std::string line;
    Turtle turtle;
    std::vector<std::uint32_t> motors;
    bool header_seen = false;
    while (std::getline(lines, line)) {
      if (line.starts_with("#")) continue;
      if (!header_seen) {
        EXPECT_EQ(line, "step,segment,bend,angle_deg,feed,motor");
        header_seen = true;
        continue;
      }
      std::istringstream row(line);
      std::string step, segment, bend, angle, feed, motor;
      std::getline(row, step, ',');
      std::getline(row, segment, ',');
      std::getline(row, bend, ',');
      std::getline(row, angle, ',');
      std::getline(row, feed, ',');
      std::getline(row, motor, ',');
      turtle.Bend(bend, std::stod(angle));
      if (motor == "1") motors.push_back(static_cast<std::uint32_t>(std::stoul(segment)));
      turtle.Feed(std::stod(feed));  // Millimetres.
    }
    const FoldedRibbon ribbon = FoldRibbon(pattern, 10, folding);
    ExpectSamePoses(turtle, ribbon, 1000.0);
    ASSERT_EQ(motors.size(), ribbon.motors.size());
    for (std::size_t j = 0; j < motors.size(); ++j) EXPECT_EQ(motors[j], ribbon.motors[j].boundary);
  }
}

TEST_P(PrintSequenceGeometry, TheGcodeReplayedGivesTheFoldedPoses) {
  FoldingConfig folding;
  folding.geometry = GetParam();
  folding.segment_length_m = 0.37;  // Not a round number of millimetres per segment.
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const FoldPattern pattern = Pattern(seed, 60, 15);
    const std::string gcode =
        PrintGcode(PrintSequence(pattern, 15, folding), MaterialOf(folding.geometry));
    EXPECT_THAT(gcode, HasSubstr("G21"));
    EXPECT_THAT(gcode, HasSubstr("G90"));
    std::istringstream lines(gcode);
    std::string line;
    Turtle turtle;
    double c = 0.0;
    double a = 0.0;  // The head's axis turned in the ribbon's plane: 45 left crease, -45 right.
    double fed = 0.0;
    int motors = 0;
    while (std::getline(lines, line)) {
      if (const auto comment = line.find(';'); comment != std::string::npos) line.resize(comment);
      if (line.starts_with("G0 C")) {
        c = std::stod(line.substr(4));
        const auto at = line.find(" A");
        a = at == std::string::npos ? 0.0 : std::stod(line.substr(at + 2));
      }
      if (line.starts_with("G1 B")) {
        const double b = std::stod(line.substr(4));
        if (b != 0.0 && a != 0.0) {
          EXPECT_GT(b, 0.0) << "a crease folds towards the normal";
          turtle.Bend(a > 0 ? "left-crease" : "right-crease", std::fabs(b));
        } else if (b != 0.0) {
          const bool about_width = c == 0.0;
          turtle.Bend(about_width ? (b > 0 ? "up" : "down") : (b > 0 ? "left" : "right"),
                      std::fabs(b));
        }
      }
      if (line.starts_with("M100")) ++motors;
      if (line.starts_with("G1 X")) {
        const double x = std::stod(line.substr(4));
        turtle.Feed(x - fed);
        fed = x;
      }
    }
    const FoldedRibbon ribbon = FoldRibbon(pattern, 15, folding);
    ExpectSamePoses(turtle, ribbon, 1000.0);
    EXPECT_EQ(motors, static_cast<int>(ribbon.motors.size()));
    EXPECT_TRUE(gcode.ends_with("M30\n"));
  }
}

TEST(PrintSequence, TheDefaultGeometryKeepsTheFormatsAsTheyWere) {
  // Perpendicular folds print as before the creases existed: no A axis, no crease names.
  const FoldPattern pattern = Pattern(3, 60, 15);
  const auto steps = PrintSequence(pattern, 15, FoldingConfig{});
  EXPECT_THAT(PrintGcode(steps, RibbonMaterial{}), ::testing::Not(HasSubstr(" A")));
  EXPECT_THAT(PrintCsv(steps, RibbonMaterial{}), ::testing::Not(HasSubstr("crease")));
  EXPECT_THAT(PrintCsv(steps, MaterialOf(FoldGeometry::kDiagonalCrease)),
              HasSubstr(",left-crease,"));
}

TEST(PrintSequence, TheHeaderStatesTheRibbon) {
  const FoldPattern pattern(60, Fold::kNone);
  const std::string csv =
      PrintCsv(PrintSequence(pattern, 30, FoldingConfig{}), RibbonMaterial{0.4, 0.1, 0.1, 30});
  EXPECT_THAT(csv, HasSubstr("60 segments, a hinge motor every 30"));
  EXPECT_THAT(csv, HasSubstr("400 mm wide x 100 mm thick, density 0.1 kg/m^3"));
}

}  // namespace
}  // namespace ribo
