// Fold check: print order, with per-part bounding boxes and per-segment bounding spheres culling
// the pairs that cannot touch before the exact oriented-box test.
#include "common/ribbon/fold_collision.h"

#include <optional>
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

// The ribbon's boxes with the bounds that cull pairs before the exact test.
class FoldScan {
 public:
  FoldScan(const FoldedRibbon& ribbon, double tolerance)
      : ribbon_(ribbon), tolerance_(tolerance), k_(ribbon.motor_spacing) {
    segment_bounds_.reserve(ribbon.segments.size());
    for (const SegmentBox& box : ribbon.segments) {
      segment_bounds_.push_back(BoundsOf(box, ribbon.half_extents));
    }
    part_bounds_.assign(ribbon.num_parts(), segment_bounds_[0]);
    for (std::uint32_t s = 0; s < ribbon.segments.size(); ++s) {
      Aabb& part = part_bounds_[s / k_];
      part.lo = part.lo.cwiseMin(segment_bounds_[s].lo);
      part.hi = part.hi.cwiseMax(segment_bounds_[s].hi);
    }
  }

  // The first segment of part `part` that overlaps segment `later`, if any.
  std::optional<std::uint32_t> OverlapInPart(std::uint32_t part, std::uint32_t later) const {
    if (!part_bounds_[part].Overlaps(segment_bounds_[later])) return std::nullopt;
    const OrientedBox later_box = BoxOf(later);
    for (std::uint32_t earlier = part * k_; earlier < (part + 1) * k_; ++earlier) {
      const Eigen::Vector3d gap = ribbon_.segments[earlier].center - later_box.center;
      if (gap.squaredNorm() >= reach2_) continue;
      if (!segment_bounds_[earlier].Overlaps(segment_bounds_[later])) continue;
      if (BoxesOverlap(BoxOf(earlier), later_box, tolerance_)) return earlier;
    }
    return std::nullopt;
  }

  // How many segments of part `part` overlap segment `later`.
  std::uint32_t OverlapsInPart(std::uint32_t part, std::uint32_t later) const {
    if (!part_bounds_[part].Overlaps(segment_bounds_[later])) return 0;
    const OrientedBox later_box = BoxOf(later);
    std::uint32_t count = 0;
    for (std::uint32_t earlier = part * k_; earlier < (part + 1) * k_; ++earlier) {
      const Eigen::Vector3d gap = ribbon_.segments[earlier].center - later_box.center;
      if (gap.squaredNorm() >= reach2_) continue;
      if (!segment_bounds_[earlier].Overlaps(segment_bounds_[later])) continue;
      if (BoxesOverlap(BoxOf(earlier), later_box, tolerance_)) ++count;
    }
    return count;
  }

  bool PartsOverlap(std::uint32_t part, std::uint32_t later_part) const {
    if (!part_bounds_[part].Overlaps(part_bounds_[later_part])) return false;
    for (std::uint32_t later = later_part * k_; later < (later_part + 1) * k_; ++later) {
      if (OverlapInPart(part, later)) return true;
    }
    return false;
  }

 private:
  OrientedBox BoxOf(std::uint32_t s) const {
    return OrientedBox{ribbon_.segments[s].center, ribbon_.segments[s].axes, ribbon_.half_extents};
  }

  const FoldedRibbon& ribbon_;
  double tolerance_;
  std::uint32_t k_;
  std::vector<Aabb> segment_bounds_;
  std::vector<Aabb> part_bounds_;
  // Two boxes can only overlap when their centres are closer than twice the half diagonal.
  double reach_ = 2.0 * ribbon_.half_extents.norm();
  double reach2_ = reach_ * reach_;
};

}  // namespace

std::optional<SegmentPair> FindFoldCollision(const FoldedRibbon& ribbon, double tolerance) {
  const std::uint32_t k = ribbon.motor_spacing;
  if (ribbon.num_parts() < 3) return std::nullopt;  // No two parts are two motors apart.
  const FoldScan scan(ribbon, tolerance);
  for (std::uint32_t later = 2 * k; later < ribbon.segments.size(); ++later) {
    for (std::uint32_t part = 0; part + 2 <= later / k; ++part) {
      if (const auto earlier = scan.OverlapInPart(part, later)) return SegmentPair{*earlier, later};
    }
  }
  return std::nullopt;
}

double OverlappingPartShare(const FoldedRibbon& ribbon, double tolerance) {
  const std::uint32_t parts = ribbon.num_parts();
  if (parts < 3) return 0.0;
  const FoldScan scan(ribbon, tolerance);
  std::uint32_t overlapping = 0;
  std::uint32_t pairs = 0;
  for (std::uint32_t later = 2; later < parts; ++later) {
    for (std::uint32_t part = 0; part + 2 <= later; ++part) {
      ++pairs;
      overlapping += scan.PartsOverlap(part, later) ? 1 : 0;
    }
  }
  return static_cast<double>(overlapping) / static_cast<double>(pairs);
}

std::uint32_t OverlappingSegmentPairs(const FoldedRibbon& ribbon, double tolerance) {
  const std::uint32_t k = ribbon.motor_spacing;
  const FoldScan scan(ribbon, tolerance);
  std::uint32_t count = 0;
  for (std::uint32_t later = k; later < ribbon.segments.size(); ++later) {
    for (std::uint32_t part = 0; part < later / k; ++part)
      count += scan.OverlapsInPart(part, later);
  }
  return count;
}

}  // namespace ribo
