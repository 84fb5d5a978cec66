// Splitting a folded ribbon into box geoms.
#include "worker/sim/body_plan.h"

namespace ribo {
namespace {

PartBox SegmentAsBox(const FoldedRibbon& ribbon, std::uint32_t s) {
  const SegmentBox& segment = ribbon.segments[s];
  return PartBox{segment.center, segment.axes, ribbon.half_extents, segment.part, s, s};
}

}  // namespace

std::vector<PartBox> PlanBoxes(const FoldedRibbon& ribbon, BoxPlan plan) {
  std::vector<PartBox> boxes;
  boxes.reserve(ribbon.segments.size());
  for (std::uint32_t s = 0; s < ribbon.segments.size(); ++s) {
    const SegmentBox& segment = ribbon.segments[s];
    // Without a fold the turtle's frame is carried over unchanged, so equal axes are bitwise
    // equal and mark a straight continuation.
    const bool extends = plan == BoxPlan::kStraightRunsMerged && !boxes.empty() &&
                         boxes.back().part == segment.part && boxes.back().axes == segment.axes;
    if (!extends) {
      boxes.push_back(SegmentAsBox(ribbon, s));
      continue;
    }
    PartBox& run = boxes.back();
    run.last_segment = s;
    const double count = s - run.first_segment + 1;
    run.half_extents.x() = count * ribbon.half_extents.x();
    run.center = (ribbon.segments[run.first_segment].center + segment.center) / 2.0;
  }
  return boxes;
}

bool BoxesMayTouch(const PartBox& a, const PartBox& b) {
  if (a.part == b.part) return false;
  // Boxes of different parts that are neighbours along the ribbon meet at a hinge.
  return a.last_segment + 1 != b.first_segment && b.last_segment + 1 != a.first_segment;
}

}  // namespace ribo
