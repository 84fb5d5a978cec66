// Fold check: print order, with per-part bounding boxes and per-segment bounding spheres culling
// the pairs that cannot touch before the exact oriented-box test.
#include "common/ribbon/fold_collision.h"

#include <vector>

#include "common/ribbon/box_overlap.h"

namespace ribo {
namespace {

struct Aabb {
  Eigen::Vector3d lo;
  Eigen::Vector3d hi;

  bool Overlaps(const Aabb& other) const {
    return (lo.array() <= other.hi.array()).all() && (other.lo.array() <= hi.array()).all();
  }
};

Aabb BoundsOf(const SegmentBox& box, const Eigen::Vector3d& half_extents) {
  const Eigen::Vector3d reach = box.axes.cwiseAbs() * half_extents;
  return {box.center - reach, box.center + reach};
}

}  // namespace

std::optional<SegmentPair> FindFoldCollision(const FoldedRibbon& ribbon, double tolerance) {
  const std::uint32_t k = ribbon.motor_spacing;
  const std::uint32_t parts = ribbon.num_parts();
  if (parts < 3) return std::nullopt;  // No two parts are two motors apart.

  std::vector<Aabb> segment_bounds;
  segment_bounds.reserve(ribbon.segments.size());
  for (const SegmentBox& box : ribbon.segments) {
    segment_bounds.push_back(BoundsOf(box, ribbon.half_extents));
  }
  std::vector<Aabb> part_bounds(parts, segment_bounds[0]);
  for (std::uint32_t s = 0; s < ribbon.segments.size(); ++s) {
    Aabb& part = part_bounds[s / k];
    part.lo = part.lo.cwiseMin(segment_bounds[s].lo);
    part.hi = part.hi.cwiseMax(segment_bounds[s].hi);
  }

  // Two boxes can only overlap when their centres are closer than twice the half diagonal.
  const double reach = 2.0 * ribbon.half_extents.norm();
  const double reach2 = reach * reach;
  const auto box_of = [&](std::uint32_t s) {
    return OrientedBox{ribbon.segments[s].center, ribbon.segments[s].axes, ribbon.half_extents};
  };
  for (std::uint32_t later = 2 * k; later < ribbon.segments.size(); ++later) {
    const std::uint32_t later_part = later / k;
    const OrientedBox later_box = box_of(later);
    for (std::uint32_t part = 0; part + 2 <= later_part; ++part) {
      if (!part_bounds[part].Overlaps(segment_bounds[later])) continue;
      for (std::uint32_t earlier = part * k; earlier < (part + 1) * k; ++earlier) {
        const Eigen::Vector3d gap = ribbon.segments[earlier].center - later_box.center;
        if (gap.squaredNorm() >= reach2) continue;
        if (!segment_bounds[earlier].Overlaps(segment_bounds[later])) continue;
        if (BoxesOverlap(box_of(earlier), later_box, tolerance)) {
          return SegmentPair{earlier, later};
        }
      }
    }
  }
  return std::nullopt;
}

}  // namespace ribo
