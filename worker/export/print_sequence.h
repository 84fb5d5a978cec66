// Instructions for a ribbon printer that forms the robot by guided bending (the paper's next
// step, section 6): per segment, the bend to make before feeding it, the length to feed, and
// whether a hinge motor is embedded where it starts. As a CSV for any machine, and as G-code for
// a generic two-axis wire bender. Pure: text in memory. docs/model.md "Printing" states both.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/ribbon/fold_pattern.h"
#include "common/ribbon/ribbon_config.h"

namespace ribo {

struct PrintStep {
  std::uint32_t segment = 0;
  Fold bend = Fold::kNone;    // Before the segment is fed, in the ribbon's own frame.
  double bend_deg = 0.0;      // 0 without a bend.
  double feed_m = 0.0;        // The segment's length.
  bool motor_before = false;  // A hinge motor joins this segment to the one before.
};

// REQUIRES: pattern.size() is a positive multiple of motor_spacing.
std::vector<PrintStep> PrintSequence(const FoldPattern& pattern, std::uint32_t motor_spacing,
                                     const FoldingConfig& folding);

// What the ribbon is, for the header of both formats.
struct RibbonMaterial {
  double width_m = 0.4;
  double thickness_m = 0.1;
  double density_kg_per_m3 = 0.1;
  std::uint32_t motor_spacing = 1;
  FoldGeometry geometry = FoldGeometry::kPerpendicular;  // What a left or right bend is.
};

// CSV: '#' header lines (the ribbon's cross-section and material, the units, what a bend
// means), then `step,segment,bend,angle_deg,feed,motor` with bend none, up, down, left or right
// (left-crease or right-crease with FoldGeometry::kDiagonalCrease), the feed in millimetres,
// and motor 1 where a hinge motor is embedded before the segment.
std::string PrintCsv(const std::vector<PrintStep>& steps, const RibbonMaterial& material);

// G-code (ribo's generic dialect, docs/model.md "Printing"): G21 G90, then per segment: for a
// bend, `G0 C0` or `G0 C90` (the bend head's axis: the ribbon's width or its normal; with
// diagonal creases `G0 C0 A<0|45|-45>`, the axis turned in the ribbon's plane onto a diagonal),
// `G1 B<+-angle>` and `G1 B0` back; `M100 P<motor>` to embed motor j; `G1 X<fed>` with the
// ribbon fed so far. Ends with M30.
std::string PrintGcode(const std::vector<PrintStep>& steps, const RibbonMaterial& material);

}  // namespace ribo
