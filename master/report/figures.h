// The report's figures as gnuplot scripts: each script holds its own data (inline data blocks)
// and writes one SVG file, so a researcher can restyle and re-render any figure alone. Pure:
// text in, text out; write_report.cc runs gnuplot on them.
#pragma once

#include <string>
#include <vector>

#include "common/sim/terrain.h"
#include "ribo/v1/report.pb.h"

namespace ribo {

struct FigureScript {
  std::string name;    // File name without extension: NAME.gp renders NAME.svg.
  std::string title;   // For the page.
  std::string script;  // gnuplot commands; the output file is set by the script.
};

// Fig. 5 (final best fitness per treatment), Fig. 6 (best fitness over evaluations), Fig. 7
// (collisions on and off, when the sweep has such pairs), lengths chosen by variable-length
// treatments (when it has them), the claims' p-values against the budget (when the report
// has claims), SearchScripts, and one chart a rescore (physics-NAME) when the report has them.
std::vector<FigureScript> ChartScripts(const ::ribo::v1::Report& report);

// The search modes' charts, part of ChartScripts: the archive's size over generations (when the
// report has novelty or MAP-Elites treatments), and MAP-Elites' coverage and QD-score.
std::vector<FigureScript> SearchScripts(const ::ribo::v1::Report& report);

// A robot drawn in 3D as folded: grey segments, red motors (the paper's Fig. 8), to NAME.svg.
// With `segments_shown` less than the robot's length, only the first segments (the folding in
// progress, Fig. 9). With `ground` (rough or steps), the ground under the robot and a metre
// around it (on stairs the first two steps too), in the replay's colour, raised or lowered to touch
// the robot's lowest point, as the simulation drops it onto the highest point under it.
// gnuplot's view of one robot drawn alone on a canvas of width x height pixels: ranges a cube
// about it, and the scale at which its projection fills the plot area. Autoscaled, a long robot
// is a hairline and a tall one is cut.
std::string FittedRobotView(const ::ribo::v1::FoldedRobot& robot, int width, int height);

FigureScript RobotScript(const ::ribo::v1::FoldedRobot& robot, const std::string& name,
                         const std::string& title, std::uint32_t segments_shown, int width,
                         int height, const Terrain* ground = nullptr);

// The folding of one robot segment by segment: `panels` stages side by side, to NAME.svg.
FigureScript FoldingScript(const ::ribo::v1::FoldedRobot& robot, const std::string& name,
                           int panels);

}  // namespace ribo
