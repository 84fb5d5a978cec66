// Geometry of a folded ribbon: where every segment box lies, which part it belongs to, and
// where the hinge motors sit (docs/model.md "Geometry"; turtle frame f, l, n).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "common/ribbon/fold_pattern.h"
#include "common/ribbon/ribbon_config.h"

namespace ribo {

struct SegmentBox {
  Eigen::Vector3d center;  // m.
  Eigen::Matrix3d axes;    // Columns: feed f, width l, normal n (orthonormal, right-handed).
  std::uint32_t part = 0;  // Rigid part: segment index / motor spacing.
};

struct Motor {
  std::uint32_t boundary = 0;  // First segment after the hinge; a multiple of the spacing.
  Eigen::Vector3d anchor;      // Centre of the shared edge, on the ribbon's centre line. m.
  Eigen::Vector3d axis;        // The width axis l at the hinge.
};

struct FoldedRibbon {
  std::vector<SegmentBox> segments;
  std::vector<Motor> motors;     // In order along the ribbon; motor j joins parts j and j + 1.
  Eigen::Vector3d half_extents;  // Of every segment box, along f, l, n. m.
  std::uint32_t motor_spacing = 1;

  std::uint32_t num_parts() const {
    return static_cast<std::uint32_t>(segments.size()) / motor_spacing;
  }
};

// The printer's turns in its own frame, applied on the right (R' = R * turn), by Fold: none,
// then up and down about l (f towards +n, -n), then left and right, which turn f towards +l and
// -l: about n (kPerpendicular), or as creases along the diagonals (f + l)/sqrt 2 and
// (f - l)/sqrt 2 that fold the next segment towards +n, as up does (kDiagonalCrease;
// docs/model.md "Geometry").
std::array<Eigen::Matrix3d, 5> FoldTurns(double fold_angle_deg, FoldGeometry geometry);

// Lays the segments end to end from the origin, starting with f = +x, l = +y, n = +z. A fold
// before segment p rotates the frame by its turn (FoldTurns) about the boundary where segment p
// starts. REQUIRES: pattern.size() is a positive multiple of motor_spacing.
FoldedRibbon FoldRibbon(const FoldPattern& pattern, std::uint32_t motor_spacing,
                        const FoldingConfig& folding);

}  // namespace ribo
