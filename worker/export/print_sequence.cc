// The print sequence of a fold pattern, as CSV and as G-code.
#include "worker/export/print_sequence.h"

#include <cstdio>

namespace ribo {
namespace {

const char* BendName(Fold fold, FoldGeometry geometry) {
  const bool crease = geometry == FoldGeometry::kDiagonalCrease;
  switch (fold) {
    case Fold::kNone:
      return "none";
    case Fold::kUp:
      return "up";
    case Fold::kDown:
      return "down";
    case Fold::kLeft:
      return crease ? "left-crease" : "left";
    case Fold::kRight:
      return crease ? "right-crease" : "right";
  }
  return "none";
}

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.10g", value);
  return text;
}

std::string Header(const RibbonMaterial& m, std::size_t segments, const char* comment) {
  const std::string c = comment;
  return c + " ribo print sequence: " + std::to_string(segments) + " segments, a hinge motor " +
         "every " + std::to_string(m.motor_spacing) + "\n" + c + " ribbon cross-section " +
         Number(1e3 * m.width_m) + " mm wide x " + Number(1e3 * m.thickness_m) +
         " mm thick, density " + Number(m.density_kg_per_m3) + " kg/m^3; lengths in mm\n" + c +
         " a bend turns the feed direction before the segment is fed, in the ribbon's own frame:"
         " up/down about the width axis towards/away from the ribbon's normal, " +
         (m.geometry == FoldGeometry::kDiagonalCrease
              ? "left/right creases along the diagonal (feed + width)/sqrt 2 or (feed - width)/"
                "sqrt 2, folding the next segment towards the normal as up does\n"
              : "left/right about the normal towards/away from its width axis\n");
}

}  // namespace

std::vector<PrintStep> PrintSequence(const FoldPattern& pattern, std::uint32_t motor_spacing,
                                     const FoldingConfig& folding) {
  std::vector<PrintStep> steps;
  steps.reserve(pattern.size());
  for (std::uint32_t p = 0; p < pattern.size(); ++p) {
    PrintStep step;
    step.segment = p;
    step.bend = pattern[p];
    step.bend_deg = pattern[p] == Fold::kNone ? 0.0 : folding.fold_angle_deg;
    step.feed_m = folding.segment_length_m;
    step.motor_before = p > 0 && p % motor_spacing == 0;
    steps.push_back(step);
  }
  return steps;
}

std::string PrintCsv(const std::vector<PrintStep>& steps, const RibbonMaterial& material) {
  std::string out = Header(material, steps.size(), "#");
  out += "step,segment,bend,angle_deg,feed,motor\n";
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const PrintStep& s = steps[i];
    out += std::to_string(i) + "," + std::to_string(s.segment) + "," +
           BendName(s.bend, material.geometry) + "," + Number(s.bend_deg) + "," +
           Number(1e3 * s.feed_m) + "," + (s.motor_before ? "1" : "0") + "\n";
  }
  return out;
}

std::string PrintGcode(const std::vector<PrintStep>& steps, const RibbonMaterial& material) {
  std::string out = Header(material, steps.size(), ";");
  const bool creases = material.geometry == FoldGeometry::kDiagonalCrease;
  out += creases ? "; C0: bend about the width axis turned in the ribbon's plane by A towards the"
                   " feed (A45: the diagonal (feed + width)/sqrt 2, the left crease; A-45: (feed -"
                   " width)/sqrt 2, the right crease), B+ towards the normal\n"
                 : "; C0: bend about the width axis, B+ towards the normal (up); C90: bend about"
                   " the normal, B+ towards the width axis (left)\n";
  out += "; X: ribbon fed so far; C: the bend head's axis; B: its bend angle (all absolute)\n";
  out += "G21 ; millimetres\nG90 ; absolute positions\n";
  std::uint32_t motor = 0;
  double fed_m = 0.0;
  for (const PrintStep& s : steps) {
    out += "; segment " + std::to_string(s.segment) + "\n";
    if (s.bend != Fold::kNone) {
      const bool about_width = s.bend == Fold::kUp || s.bend == Fold::kDown;
      if (creases) {
        // Up and down at A0; both creases fold towards the normal, as up does.
        const char* a = about_width ? "0" : s.bend == Fold::kLeft ? "45" : "-45";
        out += std::string("G0 C0 A") + a + "\n";
        out += "G1 B" + Number(s.bend == Fold::kDown ? -s.bend_deg : s.bend_deg) + "\nG1 B0\n";
      } else {
        const bool positive = s.bend == Fold::kUp || s.bend == Fold::kLeft;
        out += std::string("G0 C") + (about_width ? "0" : "90") + "\n";
        out += "G1 B" + Number(positive ? s.bend_deg : -s.bend_deg) + "\nG1 B0\n";
      }
    }
    if (s.motor_before) out += "M100 P" + std::to_string(motor++) + " ; embed hinge motor\n";
    fed_m += s.feed_m;
    out += "G1 X" + Number(1e3 * fed_m) + "\n";
  }
  out += "M30\n";
  return out;
}

}  // namespace ribo
