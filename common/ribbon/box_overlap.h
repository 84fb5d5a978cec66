// Oriented-box overlap by the separating axis theorem, with a penetration tolerance.
#pragma once

#include <Eigen/Core>

namespace ribo {

struct OrientedBox {
  Eigen::Vector3d center;
  Eigen::Matrix3d axes;          // Columns are the box's unit axes.
  Eigen::Vector3d half_extents;  // Along each axis.
};

// True when the boxes interpenetrate by more than `tolerance` along every one of the 15
// candidate separating axes, i.e. they overlap and do not merely touch. Cross-product axes of
// (near-)parallel edges are skipped: the face axes decide those cases.
bool BoxesOverlap(const OrientedBox& a, const OrientedBox& b, double tolerance);

}  // namespace ribo
