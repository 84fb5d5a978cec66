// Morphology: what a folded ribbon looks like as the printer lays it, before the fold check, in
// numbers the search modes beyond the paper compare (docs/model.md "Search beyond the paper").
// Pure.
#pragma once

#include <Eigen/Core>

#include "common/ribbon/fold_pattern.h"
#include "common/ribbon/geometry.h"

namespace ribo {

struct Morphology {
  Eigen::Vector3d end_point = Eigen::Vector3d::Zero();  // The far end from the start. m.
  Eigen::Vector3d extents = Eigen::Vector3d::Zero();    // Of the box around every segment. m.
  double height_ratio = 0.0;  // extents z over the larger of extents x and y.
  double fold_share = 0.0;    // The share of segments that fold from the one before.
};

// REQUIRES: `ribbon` folded from `pattern`, at least one segment.
Morphology MorphologyOf(const FoldPattern& pattern, const FoldedRibbon& ribbon);

}  // namespace ribo
