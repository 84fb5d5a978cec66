// gnuplot scripts for the report's charts and robots.
#include "master/report/figures.h"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <string>

#include "common/util/number_text.h"
#include "master/report/claims.h"
#include "master/report/report_data.h"
#include "master/report/statistics.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

// gnuplot strings in single quotes: a quote is doubled.
std::string Quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\'')
      out += "''";
    else
      out += c;
  }
  return out + "'";
}

// A string column of inline data: double quotes, which gnuplot's data parser reads as one field.
std::string DataString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? '\'' : c;
  return out + "\"";
}

// The style of the index-th line: gnuplot's colours repeat after 8, so each further 8 lines are
// dashed differently and a sweep of 12 treatments has 12 distinguishable lines.
std::string LineStyle(int index) {
  constexpr int kColours = 8;
  const std::string colour = "lc " + std::to_string(index % kColours + 1);
  return index < kColours ? colour : colour + " dt " + std::to_string(index / kColours + 1);
}

// The half-width of the 95% confidence interval of a summary's mean; 0 below two runs.
double HalfWidth(const pb::SampleSummary& s) { return MeanHalfWidth(s.n(), s.sd()).value_or(0.0); }

// "n = 20 runs", or "n = 10-40 runs" where bars have different run counts.
std::string RunsText(const std::vector<std::uint32_t>& runs) {
  if (runs.empty()) return "no runs";
  const auto [low, high] = std::ranges::minmax(runs);
  if (low == high) return "n = " + Count(low, "run");
  return "n = " + std::to_string(low) + "-" + std::to_string(high) + " runs";
}

// Every script starts from gnuplot's defaults: the report renders them all in one gnuplot
// process, where one script's labels, tics and key would otherwise carry into the next.
std::string Header(const std::string& name, int width, int height) {
  return "reset\nset terminal svg size " + std::to_string(width) + "," + std::to_string(height) +
         " dynamic enhanced font 'sans,12' background rgb 'white'\nset output " +
         Quoted(name + ".svg") + "\nset encoding utf8\n";
}

// Margins that hold x tic labels rotated by -30 degrees, the longest `longest` characters: it
// reaches down half its length (in character widths, about 2.5 to a line) and right cos 30 of it.
std::string RotatedLabelMargins(std::size_t longest) {
  const auto chars = static_cast<double>(longest);
  return "set bmargin " + std::to_string(static_cast<int>(chars / 5.0) + 3) + "\nset rmargin " +
         std::to_string(static_cast<int>(chars * 0.87) + 2) + "\n";
}

// A width that gives each of `bars` bars about 50 pixels beside the right margin's labels.
int ChartWidth(std::size_t bars, std::size_t longest) {
  return std::max(900, static_cast<int>(50 * bars + 7 * longest + 150));
}

std::string Label(const pb::TreatmentResult& t) {
  if (t.variable_length()) return t.name() + " (variable)";
  return t.name() + " (" + Count(t.motors(), "motor") + ")";
}

// The group a treatment's bar stands in on Fig. 5: its ribbon's length, and the collision rule
// when it is off.
std::string LengthGroup(const pb::TreatmentResult& t) {
  std::string group =
      t.variable_length() ? "variable length" : std::to_string(t.segments()) + " segments";
  return t.collisions() ? group : group + ", collisions off";
}

// The paper's final best (mean, sd) of each sweep treatment that a claim gives it for, whether
// or not the sweep checks that claim.
std::map<std::string, pb::SampleSummary> PaperFinalBest(const pb::Report& report) {
  std::map<std::string, pb::SampleSummary> paper;
  for (const pb::ClaimTreatmentResult& t : report.claims().paper_figures()) {
    if (!t.treatment().empty()) paper.emplace(t.treatment(), t.paper());
  }
  return paper;
}

// For a treatment whose every run ended at 0, what its bar says instead of a bar: why, when the
// fold check rejected every robot of every run; nothing for a treatment with a run above 0.
std::string ZeroBarNote(const pb::TreatmentResult& t) {
  bool rejected = true;
  for (const pb::RunResult& run : t.runs()) {
    if (run.final_best_fitness() > 0.0) return "";
    rejected = rejected && std::ranges::all_of(run.fold_collision_share(),
                                               [](double share) { return share >= 1.0; });
  }
  return rejected ? "every run 0: the fold check rejected every robot" : "every run 0";
}

// Fig. 5 as the paper draws it: bars grouped by ribbon length (the group's name above it), one
// colour a motor spacing, the number of motors above each bar, and the paper's value as a black
// point beside the bar where the claims give one. A bar of zeros says why.
FigureScript FinalBestChart(const pb::Report& report) {
  static constexpr std::array<const char*, 6> kColours = {"#4c72b0", "#dd8452", "#55a868",
                                                          "#c44e52", "#8172b3", "#937860"};
  std::vector<std::string> groups;  // In the sweep's order of first appearance.
  for (const pb::TreatmentResult& t : report.treatments()) {
    if (!t.runs().empty() &&
        std::find(groups.begin(), groups.end(), LengthGroup(t)) == groups.end())
      groups.push_back(LengthGroup(t));
  }
  const std::map<std::string, pb::SampleSummary> paper = PaperFinalBest(report);
  // By spacing, smallest first (the colours' order): x, mean, sd, the motors above the bar.
  std::map<std::uint32_t, std::string> bars;
  std::string tics;
  std::string group_labels;
  std::string paper_points;
  std::size_t longest = 0;
  std::vector<std::uint32_t> runs;
  int x = 0;
  for (const std::string& group : groups) {
    const int first = x + 1;
    for (const pb::TreatmentResult& t : report.treatments()) {
      if (t.runs().empty() || LengthGroup(t) != group) continue;
      ++x;
      longest = std::max(longest, t.name().size());
      // "1 motor" rather than a bare number, which reads as the runs.
      const std::string motors = t.variable_length() ? "" : Count(t.motors(), "motor");
      bars[t.motor_spacing()] += std::to_string(x) + " " + Number(t.final_best().mean()) + " " +
                                 Number(HalfWidth(t.final_best())) + " " + DataString(motors) +
                                 "\n";
      runs.push_back(t.final_best().n());
      tics += std::string(tics.empty() ? "" : ", ") + Quoted(t.name()) + " " + std::to_string(x);
      if (const std::string note = ZeroBarNote(t); !note.empty()) {
        group_labels += "set label " + Quoted(note) + " at first " + std::to_string(x) +
                        ", graph 0.03 rotate by 90 left font ',9' noenhanced\n";
      }
      if (const auto it = paper.find(t.name()); it != paper.end()) {
        paper_points += Number(x + 0.38) + " " + Number(it->second.mean()) + " " +
                        Number(HalfWidth(it->second)) + "\n";
      }
    }
    group_labels += "set label " + Quoted(group) + " at " + Number((first + x) / 2.0) +
                    ", graph 0.96 center noenhanced\n";
    ++x;  // A gap between groups.
  }
  std::string data;
  std::string plot = "plot ";
  std::size_t i = 0;
  plot += "NaN with points ps 0 title " + Quoted("mean and 95% CI over " + RunsText(runs)) +
          ", \\\n     ";
  for (const auto& [spacing, rows] : bars) {
    const std::string block = "$x" + std::to_string(spacing);
    data += block + " << EOD\n" + rows + "EOD\n";
    const std::string colour = "lc rgb '" + std::string(kColours[i % kColours.size()]) + "'";
    plot += std::string(i == 0 ? "" : ", \\\n     ") + block + " using 1:2:3 with boxerrorbars " +
            colour + " title " + Quoted("a motor every " + std::to_string(spacing) + " segments") +
            ", \\\n     " + block +
            " using 1:($2+$3):4 with labels offset 0,0.8 font ',10' notitle";
    ++i;
  }
  if (!paper_points.empty()) {
    data += "$paper << EOD\n" + paper_points + "EOD\n";
    plot +=
        ", \\\n     $paper using 1:2:3 with yerrorbars pt 7 ps 0.8 lc rgb 'black' "
        "title 'the paper (mean and 95% CI from its text: sd, runs)'";
  }
  if (bars.empty()) plot = "set label 'no run yet' at graph 0.5,0.5 center\nplot NaN notitle";
  return {"fig5-final-best",
          "Final best fitness per treatment, grouped by ribbon length (mean and 95% confidence "
          "interval over runs; the motors above each bar)",
          Header("fig5-final-best", ChartWidth(static_cast<std::size_t>(x), longest),
                 400 + 4 * static_cast<int>(longest)) +
              data +
              "set title 'Final best fitness (Fig. 5)'\n"
              "set style fill solid 0.7 border -1\nset boxwidth 0.6\nset grid ytics\n"
              "set ylabel 'final best fitness (m, eq. 1)'\nset yrange [0:*]\n"
              "set offsets 0.6, 0.6, graph 0.2, 0\nset key tmargin center horizontal noenhanced\n"
              "set xtics nomirror rotate by -30 left noenhanced (" +
              tics + ")\n" + group_labels + RotatedLabelMargins(longest) + plot + "\n"};
}

FigureScript CurvesChart(const pb::Report& report) {
  std::string data;
  std::string plot = "plot ";
  int index = 0;
  for (const pb::TreatmentResult& t : report.treatments()) {
    if (!t.has_curve() || t.curve().mean().empty()) continue;
    const std::string block = "$curve" + std::to_string(index);
    data += block + " << EOD\n";
    for (int g = 0; g < t.curve().mean_size(); ++g) {
      data += Number(t.curve().evaluations(g)) + " " + Number(t.curve().mean(g)) + " " +
              Number(t.curve().sd(g)) + "\n";
    }
    data += "EOD\n";
    const std::string style = LineStyle(index);
    if (index > 0) plot += ", \\\n     ";
    // A best so far is seldom negative (eq. 1 can be): a band about a mean at or above 0 stops
    // at 0.
    plot += block +
            " using 1:($2>=0 && $2<$3 ? 0 : $2-$3):($2+$3) with filledcurves fs transparent "
            "solid 0.15 " +
            style + " notitle, \\\n     " + block + " using 1:2 with lines lw 2 " + style +
            " title " + Quoted(Label(t));
    ++index;
  }
  return {"fig6-best-over-evaluations",
          "Best fitness over evaluations (mean over runs, band: one standard deviation)",
          Header("fig6-best-over-evaluations", 900, 420) + data +
              "set title 'Best fitness over evaluations (Fig. 6)'\n"
              "set grid\nset xlabel 'evaluations (robots simulated or rejected)'\n"
              "set ylabel 'best fitness so far (m, eq. 1)'\n"
              // From 0 unless a mean is below it, with the border behind the lines so that a
              // treatment at 0 shows.
              "set yrange [*<0:*]\nset border back\n"
              "set key outside right noenhanced\n" +
              (index ? plot + "\n"
                     : "set label 'no generation finished yet' at graph 0.5,0.5 "
                       "center\nplot NaN notitle\n")};
}

FigureScript CollisionChart(const pb::Report& report) {
  std::string data = "$pairs << EOD\n";
  std::size_t longest = 0;
  std::vector<std::uint32_t> on_runs;
  std::vector<std::uint32_t> off_runs;
  for (const pb::CollisionContrast& c : report.collision_contrasts()) {
    const pb::TreatmentResult* on = FindTreatment(report, c.collisions_on());
    const pb::TreatmentResult* off = FindTreatment(report, c.collisions_off());
    const std::string label = c.collisions_on() + " / " + c.collisions_off();
    longest = std::max(longest, label.size());
    data += DataString(label) + " " + Number(on->final_best().mean()) + " " +
            Number(HalfWidth(on->final_best())) + " " + Number(off->final_best().mean()) + " " +
            Number(HalfWidth(off->final_best())) + "\n";
    on_runs.push_back(on->final_best().n());
    off_runs.push_back(off->final_best().n());
  }
  data += "EOD\n";
  const auto pairs = static_cast<std::size_t>(report.collision_contrasts_size());
  return {"fig7-collisions",
          "Final best fitness with the collision rule on and off for the same ribbons (mean and "
          "95% confidence interval over runs)",
          Header("fig7-collisions", ChartWidth(2 * pairs, longest),
                 400 + 4 * static_cast<int>(longest)) +
              data +
              "set title 'Final best fitness, collisions on and off (Fig. 7)'\n"
              "set style data histogram\nset style histogram errorbars gap 2 lw 1\n"
              "set style fill solid 0.7 border -1\nset grid ytics\nset yrange [0:*]\n"
              "set ylabel 'final best fitness (m, eq. 1)'\n"
              "set xtics nomirror rotate by -30 left noenhanced\n"
              "set key tmargin center horizontal noenhanced\n" +
              RotatedLabelMargins(longest) + "plot $pairs using 2:3:xtic(1) title " +
              Quoted("collisions on (" + RunsText(on_runs) + ")") +
              " lc rgb '#4c72b0', '' using 4:5 title " +
              Quoted("collisions off (" + RunsText(off_runs) + ")") + " lc rgb '#dd8452'\n"};
}

FigureScript LengthsChart(const pb::Report& report) {
  std::string data;
  std::string plot = "plot ";
  int index = 0;
  for (const pb::TreatmentResult& t : report.treatments()) {
    if (!t.variable_length() || t.lengths().empty()) continue;
    const std::string block = "$lengths" + std::to_string(index);
    data += block + " << EOD\n";
    for (const pb::LengthCount& l : t.lengths()) {
      data += std::to_string(l.segments()) + " " + std::to_string(l.runs()) + "\n";
    }
    data += "EOD\n";
    if (index > 0) plot += ", ";
    plot += block + " using ($1+" + std::to_string(3 * index) + "):2 with boxes title " +
            Quoted(t.name());
    ++index;
  }
  return {"lengths-chosen", "Ribbon lengths of the best robots of variable-length runs",
          Header("lengths-chosen", 900, 360) + data +
              "set title 'Ribbon length of each run''s best robot, variable-length treatments'\n"
              "set style fill solid 0.7 border -1\nset boxwidth 3\nset grid ytics\n"
              "set xlabel 'segments of the best robot'\nset ylabel 'runs'\nset yrange [0:*]\nset "
              "key noenhanced\n" +
              plot + "\n"};
}

// A per-generation series of each run of a search mode, as the report keeps it.
using RunSeries = std::function<std::vector<double>(const pb::RunResult&)>;

// Treatments whose runs have the series: its mean over the runs per generation, one line each.
// `yrange` is gnuplot's: "[0:*]" for counts and shares, "[*:*]" for a sum that can be negative.
FigureScript SearchChart(const pb::Report& report, const std::string& name,
                         const std::string& title, const std::string& ylabel,
                         const std::string& yrange, const RunSeries& series) {
  std::string data;
  std::string plot = "plot ";
  int index = 0;
  for (const pb::TreatmentResult& t : report.treatments()) {
    std::vector<std::vector<double>> runs;
    std::size_t generations = std::numeric_limits<std::size_t>::max();
    for (const pb::RunResult& run : t.runs()) {
      runs.push_back(series(run));
      generations = std::min(generations, runs.back().size());
    }
    if (runs.empty() || generations == 0) continue;
    const std::string block = "$search" + std::to_string(index);
    data += block + " << EOD\n";
    for (std::size_t g = 0; g < generations; ++g) {
      double sum = 0.0;
      for (const std::vector<double>& run : runs) sum += run[g];
      data += std::to_string(g) + " " + Number(sum / static_cast<double>(runs.size())) + "\n";
    }
    data += "EOD\n";
    if (index > 0) plot += ", \\\n     ";
    plot += block + " using 1:2 with lines lw 2 " + LineStyle(index) + " title " + Quoted(Label(t));
    ++index;
  }
  return {name, title + " (mean over runs)",
          Header(name, 900, 380) + data + "set title " + Quoted(title) +
              "\nset grid\nset xlabel 'generation'\nset ylabel " + Quoted(ylabel) +
              "\nset yrange " + yrange + "\nset key outside right noenhanced\n" + plot + "\n"};
}

template <typename Values>
std::vector<double> Doubles(const Values& values) {
  return {values.begin(), values.end()};
}

Eigen::Vector3d FromProto(const pb::Vec3& v) { return {v.x(), v.y(), v.z()}; }

// The six faces of a box as gnuplot polygons (blocks separated by blank lines).
void AddBox(const Eigen::Vector3d& center, const std::array<Eigen::Vector3d, 3>& half_axes,
            std::string* out) {
  static constexpr std::array<std::array<int, 4>, 6> kFaces = {
      {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1}, {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}}};
  std::array<Eigen::Vector3d, 8> corner;
  for (int i = 0; i < 8; ++i) {
    corner[i] = center + (i & 1 ? 1.0 : -1.0) * half_axes[0] + (i & 2 ? 1.0 : -1.0) * half_axes[1] +
                (i & 4 ? 1.0 : -1.0) * half_axes[2];
  }
  for (const auto& face : kFaces) {
    for (int i : face) {
      *out +=
          Number(corner[i].x()) + " " + Number(corner[i].y()) + " " + Number(corner[i].z()) + "\n";
    }
    *out += "\n";
  }
}

// Polygons of the first `shown` segments and of the motors among them, as two data blocks.
// The segments whose fold self-avoiding folding changed, among the first `shown`.
std::vector<std::uint32_t> FallbackSegments(const pb::FoldedRobot& robot, std::uint32_t shown) {
  std::vector<std::uint32_t> changed;
  for (const pb::FoldFallback& f : robot.fallback()) {
    if (f.position() < shown && f.position() < static_cast<std::uint32_t>(robot.segment_size()))
      changed.push_back(f.position());
  }
  return changed;
}

// Data blocks $segments, $motors and $fallbacks (segments whose fold self-avoiding folding
// changed, drawn over the others in their own colour) of the first `shown` segments.
std::string RobotData(const pb::FoldedRobot& robot, std::uint32_t shown, const std::string& tag) {
  std::string segments = "$segments" + tag + " << EOD\n";
  std::string motors = "$motors" + tag + " << EOD\n";
  std::string fallbacks = "$fallbacks" + tag + " << EOD\n";
  const auto add_segment = [](const pb::SegmentPlacement& s, double grow, std::string* out) {
    const Eigen::Vector3d h = grow * FromProto(s.half_extents_m());
    AddBox(FromProto(s.center()),
           {h.x() * FromProto(s.feed_axis()), h.y() * FromProto(s.width_axis()),
            h.z() * FromProto(s.normal_axis())},
           out);
  };
  for (const pb::SegmentPlacement& s : robot.segment()) {
    if (s.index() >= shown) break;
    add_segment(s, 1.0, &segments);
  }
  const std::vector<std::uint32_t> changed = FallbackSegments(robot, shown);
  for (const std::uint32_t p : changed)
    add_segment(robot.segment(static_cast<int>(p)), 1.02, &fallbacks);
  if (changed.empty()) fallbacks += "NaN NaN NaN\n";
  for (const pb::MotorPlacement& m : robot.motor()) {
    if (m.boundary() >= shown || m.boundary() >= static_cast<std::uint32_t>(robot.segment_size()))
      continue;
    const pb::SegmentPlacement& s = robot.segment(static_cast<int>(m.boundary()));
    const Eigen::Vector3d h = FromProto(s.half_extents_m());
    // A red block across the hinge, a little wider and thicker than the ribbon.
    AddBox(FromProto(m.anchor()),
           {0.15 * h.x() * FromProto(s.feed_axis()), 1.1 * h.y() * FromProto(s.width_axis()),
            1.6 * h.z() * FromProto(s.normal_axis())},
           &motors);
  }
  if (motors.back() == '\n' && robot.motor().empty()) motors += "NaN NaN NaN\n";
  return segments + "EOD\n" + motors + "EOD\n" + fallbacks + "EOD\n";
}

// The ground under a robot as polygons ($ground): the heightfield's cells, or the steps' blocks
// and the plane before them, over the robot's footprint and a metre around it (on stairs, to the
// end of the second step at least). Shifted in z so
// that its highest point under the footprint meets the robot's lowest corner.
std::string GroundData(const pb::FoldedRobot& robot, const Terrain& ground) {
  constexpr double kMargin = 1.0;
  Eigen::Vector3d low = Eigen::Vector3d::Constant(INFINITY);
  Eigen::Vector3d high = Eigen::Vector3d::Constant(-INFINITY);
  for (const pb::SegmentPlacement& s : robot.segment()) {
    const Eigen::Vector3d h = FromProto(s.half_extents_m());
    const Eigen::Vector3d reach = (h.x() * FromProto(s.feed_axis())).cwiseAbs() +
                                  (h.y() * FromProto(s.width_axis())).cwiseAbs() +
                                  (h.z() * FromProto(s.normal_axis())).cwiseAbs();
    low = low.cwiseMin(FromProto(s.center()) - reach);
    high = high.cwiseMax(FromProto(s.center()) + reach);
  }
  if (robot.segment().empty()) return "";
  const double shift = low.z() - ground.MaxHeightIn(low.x(), high.x(), low.y(), high.y());
  const double x0 = low.x() - kMargin;
  double x1 = high.x() + kMargin;
  // The stairs rise ahead of the robot: show it the first two steps even from afar.
  if (ground.config().kind == TerrainKind::kSteps && ground.steps().size() >= 2)
    x1 = std::max(x1, ground.steps()[1].x_end);
  const double y0 = low.y() - kMargin;
  const double y1 = high.y() + kMargin;
  std::string out = "$ground << EOD\n";
  const auto corner = [&out, shift](double x, double y, double z) {
    out += Number(x) + " " + Number(y) + " " + Number(z + shift) + "\n";
  };
  const auto flat = [&](double xa, double xb) {
    if (xb <= xa) return;
    corner(xa, y0, 0);
    corner(xb, y0, 0);
    corner(xb, y1, 0);
    corner(xa, y1, 0);
    out += "\n";
  };
  const TerrainConfig& config = ground.config();
  if (config.kind == TerrainKind::kRough && ground.samples_per_side() >= 2) {
    const std::uint32_t n = ground.samples_per_side();
    const double cell = config.rough_cell_m;
    const double half = (n - 1) * cell / 2;
    const auto index = [&](double v) {
      return static_cast<std::uint32_t>(std::clamp((v + half) / cell, 0.0, n - 1.0));
    };
    const auto at = [&](std::uint32_t i, std::uint32_t j) {
      corner(-half + i * cell, -half + j * cell, ground.heights()[j * n + i]);
    };
    for (std::uint32_t j = index(y0); j < index(y1); ++j) {
      for (std::uint32_t i = index(x0); i < index(x1); ++i) {
        at(i, j);
        at(i + 1, j);
        at(i + 1, j + 1);
        at(i, j + 1);
        out += "\n";
      }
    }
  } else if (config.kind == TerrainKind::kSteps) {
    double plane_end = x1;
    for (const StepBox& step : ground.steps()) {
      const double begin = std::max(step.x_begin, x0);
      const double end = std::min(step.x_end, x1);
      plane_end = std::min(plane_end, step.x_begin);
      if (end <= begin) continue;
      AddBox(Eigen::Vector3d((begin + end) / 2, (y0 + y1) / 2, step.top / 2 + shift),
             {Eigen::Vector3d((end - begin) / 2, 0, 0), Eigen::Vector3d(0, (y1 - y0) / 2, 0),
              Eigen::Vector3d(0, 0, step.top / 2)},
             &out);
    }
    flat(x0, plane_end);
  }
  if (out.ends_with("<< EOD\n")) flat(x0, x1);  // Beyond the heightfield: the plane.
  return out + "EOD\n";
}

// The view every robot drawing shares (gnuplot's rot_x, rot_z).
constexpr double kViewRotX = 60.0;
constexpr double kViewRotZ = 30.0;

std::string RobotStyle() {
  return "unset border\nunset tics\nunset key\n"
         "set pm3d depthorder border lc rgb '#404040' lw 0.5\nset xyplane relative 0\n";
}

// The autoscaled view, for a robot drawn with the ground around it.
std::string RobotView() { return "set view equal xyz\nset view 60,30,1.4\n" + RobotStyle(); }

// Where gnuplot puts a point of the view's unit cube on the screen: right and down, in units of
// the cube's half side (at view scale 1, one such unit is PixelsPerUnit pixels).
Eigen::Vector2d Projected(const Eigen::Vector3d& p) {
  const double z = kViewRotZ * std::numbers::pi / 180.0;
  const double x = kViewRotX * std::numbers::pi / 180.0;
  return {p.x() * std::cos(z) + p.y() * std::sin(z),
          (p.x() * std::sin(z) - p.y() * std::cos(z)) * std::cos(x) - p.z() * std::sin(x)};
}

// gnuplot (5.4) scales the view so that the cube's bounding sphere, of radius sqrt(3) half
// sides, fits the plot area: the canvas less about 52 pixels across and 72 down (margins,
// measured with tics and titles unset).
constexpr double kMarginAcross = 52.0;
constexpr double kMarginDown = 72.0;
double PixelsPerUnit(int width, int height) {
  return std::min(width - kMarginAcross, height - kMarginDown) / (2.0 * std::sqrt(3.0));
}

}  // namespace

std::string FittedRobotView(const pb::FoldedRobot& robot, int width, int height) {
  std::vector<Eigen::Vector3d> corners;
  for (const pb::SegmentPlacement& s : robot.segment()) {
    const Eigen::Vector3d h = FromProto(s.half_extents_m());
    for (const double a : {-1.0, 1.0}) {
      for (const double b : {-1.0, 1.0}) {
        for (const double c : {-1.0, 1.0}) {
          corners.emplace_back(FromProto(s.center()) + a * h.x() * FromProto(s.feed_axis()) +
                               b * h.y() * FromProto(s.width_axis()) +
                               c * h.z() * FromProto(s.normal_axis()));
        }
      }
    }
  }
  if (corners.empty()) return RobotView();
  Eigen::Vector3d low = corners.front();
  Eigen::Vector3d high = corners.front();
  for (const Eigen::Vector3d& p : corners) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  // A cube about the bounding box, moved so that the robot's projection is centred in it...
  Eigen::Vector3d centre = (low + high) / 2;
  double half = std::max((high - low).maxCoeff() / 2, 1e-6);
  Eigen::Vector2d lo_screen(std::numeric_limits<double>::max(), std::numeric_limits<double>::max());
  Eigen::Vector2d hi_screen = -lo_screen;
  for (const Eigen::Vector3d& p : corners) {
    const Eigen::Vector2d q = Projected((p - centre) / half);
    lo_screen = lo_screen.cwiseMin(q);
    hi_screen = hi_screen.cwiseMax(q);
  }
  const Eigen::Vector2d middle = (lo_screen + hi_screen) / 2;
  // A shift in x and z alone that projects onto `middle`.
  const double dx = middle.x() / std::cos(kViewRotZ * std::numbers::pi / 180.0);
  const double dz = (dx * std::sin(kViewRotZ * std::numbers::pi / 180.0) *
                         std::cos(kViewRotX * std::numbers::pi / 180.0) -
                     middle.y()) /
                    std::sin(kViewRotX * std::numbers::pi / 180.0);
  centre += half * Eigen::Vector3d(dx, 0.0, dz);
  // ...and grown to hold every corner, since gnuplot leaves out what lies outside the ranges.
  for (const Eigen::Vector3d& p : corners)
    half = std::max(half, (p - centre).cwiseAbs().maxCoeff());
  half *= 1.001;
  double across = 0.0;
  double down = 0.0;
  for (const Eigen::Vector3d& p : corners) {
    const Eigen::Vector2d q = Projected((p - centre) / half);
    across = std::max(across, std::abs(q.x()));
    down = std::max(down, std::abs(q.y()));
  }
  // ...at the scale that makes the projection fill the plot area, with a little room.
  const double unit = PixelsPerUnit(width, height);
  const double scale =
      0.94 * std::min((width - kMarginAcross) / 2 / (unit * std::max(across, 1e-9)),
                      (height - kMarginDown) / 2 / (unit * std::max(down, 1e-9)));
  std::string view = "set view equal xyz\nset view " + Number(kViewRotX) + "," + Number(kViewRotZ) +
                     "," + Number(scale) + "\n";
  const char* axes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    view += std::string("set ") + axes[i] + "range [" + Number(centre[i] - half) + ":" +
            Number(centre[i] + half) + "]\n";
  }
  return view + RobotStyle();
}

namespace {

std::string RobotPlot(const std::string& tag, bool has_motors, bool has_fallbacks = false,
                      bool has_ground = false) {
  std::string plot = "splot ";
  if (has_ground) plot += "$ground with polygons fc rgb '#b9a98f', ";
  plot += "$segments" + tag + " with polygons fc rgb '#c8ccd4'";
  if (has_motors) plot += ", $motors" + tag + " with polygons fc rgb '#d62728'";
  if (has_fallbacks) plot += ", $fallbacks" + tag + " with polygons fc rgb '#ff9f1c'";
  return plot + "\n";
}

}  // namespace

// One panel per claim that the sweep can check, against the generation at which every run's
// best so far is taken: each comparison's difference of means with its 95% CI as a band (a
// claim of no difference dashes its margin), and a share claim's share; the final p, adjusted
// as the verdict reads it, in each line's title.
FigureScript ClaimsBudgetChart(const pb::ClaimsReport& claims) {
  std::string data;
  std::vector<std::string> panels;
  int block = 0;
  std::uint32_t last = 1;
  for (const pb::ClaimResult& claim : claims.claims()) {
    if (claim.budget().empty()) continue;
    last = std::max(last, claim.final().generation());
    const int items = claim.budget(0).comparisons_size();
    std::string plot = "plot 0 with lines lc rgb '#999999' notitle";
    if (items == 0) {
      const std::string name = "$b" + std::to_string(block++);
      data += name + " << EOD\n";
      for (const pb::ClaimCheck& check : claim.budget())
        data += std::to_string(check.generation()) + " " + Number(check.share()) + "\n";
      data += "EOD\n";
      const pb::ClaimCheck& end = claim.final();
      plot += ", " + name + " using 1:2 with lines lw 1.5 " + LineStyle(0) + " title " +
              Quoted("share" + (end.has_adjusted_p() ? " (p " + Number(end.adjusted_p()) + ")"
                                                     : std::string()));
    }
    for (int i = 0; i < items; ++i) {
      const std::string name = "$b" + std::to_string(block++);
      data += name + " << EOD\n";
      for (const pb::ClaimCheck& check : claim.budget()) {
        const pb::ClaimComparisonResult& c = check.comparisons(i);
        if (!c.has_ci_low()) continue;
        data += std::to_string(check.generation()) + " " + Number(c.difference_of_means()) + " " +
                Number(c.ci_low()) + " " + Number(c.ci_high()) + "\n";
      }
      data += "EOD\n";
      const pb::ClaimComparisonResult& end = claim.final().comparisons(i);
      const std::string style = LineStyle(i);
      const std::string title =
          DescribeComparison(end) +
          (end.has_adjusted_p() ? " (p " + Number(end.adjusted_p()) + ")" : std::string());
      plot += ", " + name + " using 1:3:4 with filledcurves fs transparent solid 0.12 " + style +
              " notitle, " + name + " using 1:2 with lines lw 1.5 " + style +
              (items <= 4 ? " title " + Quoted(title) : " notitle");
      if (end.has_margin()) {
        plot += ", " + Number(end.margin()) + " with lines dt 2 " + style + " notitle, " +
                Number(-end.margin()) + " with lines dt 2 " + style + " notitle";
      }
    }
    const std::string ylabel = items == 0 ? "share of runs" : "difference of means";
    panels.push_back("set title " +
                     Quoted(claim.id() + ": " + VerdictName(claim.final().verdict())) +
                     "\nset ylabel " + Quoted(ylabel) + "\n" + plot + "\n");
  }
  const int columns = 3;
  const int rows = std::max(1, (static_cast<int>(panels.size()) + columns - 1) / columns);
  // Earlier figures of the same gnuplot process leave their settings: start afresh.
  std::string script = Header("claims-budget", 1200, 300 * rows) + "reset\n" + data +
                       "set xrange [0:" + std::to_string(last) +
                       "]\nset grid\nset xlabel 'generation'\nset key top left noenhanced font "
                       "',9'\nset title noenhanced\nset multiplot layout " +
                       std::to_string(rows) + "," + std::to_string(columns) + "\n";
  for (const std::string& panel : panels) script += panel;
  if (panels.empty())
    script +=
        "set yrange [0:1]\nset label 'no claim can be checked' at graph 0.5,0.5 center\nplot NaN "
        "notitle\n";
  // One gnuplot process draws every figure: the multiplot and titles must not reach the next.
  script += "unset multiplot\nreset\n";
  return {"claims-budget",
          "The claims against the budget: each run's best so far up to each generation; the "
          "difference of means with its 95% confidence interval (band), dashed the margin of a "
          "claim of no difference, and the final p as the verdict reads it (a claim with many "
          "comparisons draws them unlabelled)",
          script};
}

namespace {

// Each claim treatment the paper gives figures for: this sweep's final best beside the paper's
// (mean and standard deviation), the paper's alone where the sweep has no such treatment.
FigureScript PaperChart(const pb::ClaimsReport& claims) {
  std::string data = "$paper << EOD\n";
  std::vector<std::string> drawn;
  bool any_swept = false;
  for (const pb::ClaimTreatmentResult& t : claims.paper_figures()) {
    drawn.push_back(t.id());
    const bool swept = !t.treatment().empty();
    any_swept = any_swept || swept;
    data += DataString(t.id()) + " " + (swept ? Number(t.final_best().mean()) : "NaN") + " " +
            (swept ? Number(t.final_best().sd()) : "NaN") + " " + Number(t.paper().mean()) + " " +
            Number(t.paper().sd()) + "\n";
  }
  data += "EOD\n";
  std::size_t longest = 0;
  for (const std::string& id : drawn) longest = std::max(longest, id.size());
  return {"claims-paper",
          "This sweep's final best fitness beside the paper's, for each claim treatment the paper "
          "gives a figure for (mean and standard deviation)",
          Header("claims-paper", ChartWidth(2 * drawn.size(), longest),
                 360 + 4 * static_cast<int>(longest)) +
              data +
              "set style data histogram\nset style histogram errorbars gap 2 lw 1\n"
              "set style fill solid 0.6 border -1\nset grid ytics\nset yrange [0:*]\n"
              "set ylabel 'final best fitness'\nset xtics rotate by -30 left noenhanced\n"
              "set key top left noenhanced\n" +
              RotatedLabelMargins(longest) +
              // gnuplot refuses a histogram series without a valid point: without a treatment
              // of this sweep, the paper's alone.
              (any_swept ? "plot $paper using 2:3:xtic(1) title 'this sweep' lc rgb '#4c72b0', "
                           "'' using 4:5 title 'the paper' lc rgb '#8c8c8c'\n"
                         : "plot $paper using 4:5:xtic(1) title 'the paper' lc rgb '#8c8c8c'\n")};
}

}  // namespace

std::vector<FigureScript> SearchScripts(const pb::Report& report) {
  std::vector<FigureScript> scripts;
  const auto has = [&](const std::string& mode) {
    return std::any_of(report.treatments().begin(), report.treatments().end(),
                       [&](const pb::TreatmentResult& t) { return t.search().mode() == mode; });
  };
  if (has("novelty") || has("MAP-Elites")) {
    scripts.push_back(
        SearchChart(report, "search-archive", "Archive size over generations",
                    "archive (novelty: behaviours; MAP-Elites: cells)", "[0:*]",
                    [](const pb::RunResult& run) { return Doubles(run.archive_size()); }));
  }
  if (has("MAP-Elites")) {
    scripts.push_back(SearchChart(
        report, "map-elites-coverage", "MAP-Elites coverage", "share of the grid's cells filled",
        "[0:*]", [](const pb::RunResult& run) { return Doubles(run.coverage()); }));
    scripts.push_back(SearchChart(
        report, "map-elites-qd-score", "MAP-Elites QD-score", "sum of the elites' fitness (m)",
        // A valid design that walks backwards scores below 0, and so may the sum.
        "[*:*]", [](const pb::RunResult& run) { return Doubles(run.qd_score()); }));
  }
  return scripts;
}

// One rescore's figure: per treatment, the fitness as evolved, its mean over the solver seeds
// and the travel with the motors held (means over runs, bars: one standard deviation).
FigureScript PhysicsCheckChart(const pb::PhysicsCheck& check) {
  std::string data = "$physics << EOD\n";
  std::string tics;
  int x = 0;
  for (const pb::PhysicsCheckTreatment& t : check.treatments()) {
    data += std::to_string(x) + " " + Number(t.as_evolved().mean()) + " " +
            Number(t.as_evolved().sd()) + " " + Number(t.mean_over_seeds().mean()) + " " +
            Number(t.mean_over_seeds().sd()) + " " + Number(t.motors_held_travel().mean()) + " " +
            Number(t.motors_held_travel().sd()) + "\n";
    tics += std::string(x ? ", " : "") + Quoted(t.treatment()) + " " + std::to_string(x);
    ++x;
  }
  data += "EOD\n";
  const std::string name = "physics-" + check.name();
  return {name,
          "Rescore " + check.name() +
              ": each run's best robot as evolved, over solver seeds, and with its motors held "
              "(mean and standard deviation over runs)",
          Header(name, ChartWidth(3 * static_cast<std::size_t>(x), 12), 420) + data + "set title " +
              Quoted("Physics checks: " + check.name()) +
              "\nset style fill solid 0.7 border -1\nset boxwidth 0.25\nset grid ytics\n"
              "set ylabel 'fitness or travel (m)'\nset yrange [0:*]\nset offsets 0.5, 0.5, "
              "graph 0.1, 0\nset key tmargin center horizontal noenhanced\n"
              "set xtics nomirror noenhanced (" +
              tics +
              ")\nplot $physics using ($1-0.27):2 with boxes lc 1 title 'as evolved', \\\n"
              "     $physics using ($1-0.27):2:3 with yerrorbars lc black pt 0 notitle, \\\n"
              "     $physics using 1:4 with boxes lc 2 title 'mean over solver seeds', \\\n"
              "     $physics using 1:4:5 with yerrorbars lc black pt 0 notitle, \\\n"
              "     $physics using ($1+0.27):6 with boxes lc 7 title 'travel, motors held', \\\n"
              "     $physics using ($1+0.27):6:7 with yerrorbars lc black pt 0 notitle\n"};
}

std::vector<FigureScript> ChartScripts(const pb::Report& report) {
  std::vector<FigureScript> scripts = {FinalBestChart(report), CurvesChart(report)};
  if (report.has_claims()) scripts.push_back(ClaimsBudgetChart(report.claims()));
  if (!report.claims().paper_figures().empty()) scripts.push_back(PaperChart(report.claims()));
  if (!report.collision_contrasts().empty()) scripts.push_back(CollisionChart(report));
  const bool variable = std::any_of(report.treatments().begin(), report.treatments().end(),
                                    [](const auto& t) { return t.variable_length(); });
  if (variable) scripts.push_back(LengthsChart(report));
  for (FigureScript& script : SearchScripts(report)) scripts.push_back(std::move(script));
  for (const pb::PhysicsCheck& check : report.physics_checks()) {
    if (!check.treatments().empty()) scripts.push_back(PhysicsCheckChart(check));
  }
  return scripts;
}

FigureScript RobotScript(const pb::FoldedRobot& robot, const std::string& name,
                         const std::string& title, std::uint32_t segments_shown, int width,
                         int height, const Terrain* ground) {
  const std::uint32_t shown = std::min(segments_shown, robot.segments());
  const bool has_ground = ground && ground->config().kind != TerrainKind::kFlat;
  return {name, title,
          Header(name, width, height) + RobotData(robot, shown, "") +
              (has_ground ? GroundData(robot, *ground) + RobotView()
                          : FittedRobotView(robot, width, height)) +
              RobotPlot("", !robot.motor().empty(), !FallbackSegments(robot, shown).empty(),
                        has_ground)};
}

FigureScript FoldingScript(const pb::FoldedRobot& robot, const std::string& name, int panels) {
  std::string script = Header(name, 260 * panels, 300);
  // Every panel in the view of the whole robot: one scale and place, the robot growing in it.
  script += FittedRobotView(robot, 260, 300);
  script += "set multiplot layout 1," + std::to_string(panels) + "\n";
  for (int p = 1; p <= panels; ++p) {
    const std::uint32_t shown = std::max<std::uint32_t>(
        1, static_cast<std::uint32_t>(static_cast<double>(robot.segments()) * p / panels));
    const std::string tag = std::to_string(p);
    script += RobotData(robot, shown, tag);
    const std::size_t changed = FallbackSegments(robot, shown).size();
    // Self-avoiding folding: how many folds so far are not the CPPN's first choice (orange).
    script += "set title '" + std::to_string(shown) + " segments" +
              (changed ? ", " + std::to_string(changed) + " folds changed" : "") + "'\n";
    const bool motors = std::any_of(robot.motor().begin(), robot.motor().end(),
                                    [shown](const auto& m) { return m.boundary() < shown; });
    script += RobotPlot(tag, motors, changed > 0);
  }
  // One gnuplot process draws every figure: the log scale and titles must not reach the next.
  script += "unset multiplot\nreset\n";
  return {name,
          robot.fallback().empty() ? "Folding the best robot, segment by segment"
                                   : "Folding the best robot, segment by segment; orange: "
                                     "segments whose fold self-avoiding folding changed",
          script};
}

}  // namespace ribo
