// BodyPlan: the box geoms that make up the rigid parts of a folded ribbon, and which pairs of
// them may touch. The reference plan has one box per segment, the straightforward build. The
// merged plan joins each straight run of segments within a part into one longer box: the same
// solid (same volume, mass and inertia) with fewer geoms, so fewer pairs and contacts to handle.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "common/ribbon/geometry.h"

namespace ribo {

struct PartBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();        // m.
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();      // Columns f, l, n, as its segments'.
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  // Along f, l, n. m.
  std::uint32_t part = 0;
  std::uint32_t first_segment = 0;
  std::uint32_t last_segment = 0;  // Inclusive.
};

enum class BoxPlan : std::uint8_t {
  kOnePerSegment,
  kStraightRunsMerged,  // Consecutive segments of one part with the same frame share a box.
};

// The boxes in ribbon order, so that the boxes of each part are contiguous.
std::vector<PartBox> PlanBoxes(const FoldedRibbon& ribbon, BoxPlan plan);

// The contact rule during simulation (docs/model.md "Collisions"), for boxes: boxes of different
// parts may touch, except at a hinge, where the two segments that meet never count. A merged box
// holding one of those two inherits the exception; its other segments cannot reach the other
// side of the hinge anyway, since the two straight runs there form a V whose opening is at
// least 180 - 45 degrees.
bool BoxesMayTouch(const PartBox& a, const PartBox& b);

}  // namespace ribo
