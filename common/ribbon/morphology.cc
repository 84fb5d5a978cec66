// Morphology: the folded ribbon's reach, bounding box and folding.
#include "common/ribbon/morphology.h"

#include <algorithm>

namespace ribo {

Morphology MorphologyOf(const FoldPattern& pattern, const FoldedRibbon& ribbon) {
  Morphology m;
  const Eigen::Vector3d& half = ribbon.half_extents;
  Eigen::Vector3d lo = ribbon.segments.front().center;
  Eigen::Vector3d hi = lo;
  for (const SegmentBox& box : ribbon.segments) {
    const Eigen::Vector3d reach = box.axes.cwiseAbs() * half;
    lo = lo.cwiseMin(box.center - reach);
    hi = hi.cwiseMax(box.center + reach);
  }
  m.extents = hi - lo;
  // The ends: the first segment's back edge and the last one's front edge, on the centre line.
  const SegmentBox& first = ribbon.segments.front();
  const SegmentBox& last = ribbon.segments.back();
  m.end_point =
      (last.center + last.axes.col(0) * half.x()) - (first.center - first.axes.col(0) * half.x());
  m.height_ratio = m.extents.z() / std::max(m.extents.x(), m.extents.y());
  const auto folds =
      std::count_if(pattern.begin(), pattern.end(), [](Fold fold) { return fold != Fold::kNone; });
  m.fold_share = static_cast<double>(folds) / static_cast<double>(pattern.size());
  return m;
}

}  // namespace ribo
