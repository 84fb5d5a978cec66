// The printer's turtle: composing fold rotations along the ribbon.
#include "common/ribbon/geometry.h"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <numbers>

namespace ribo {

std::array<Eigen::Matrix3d, 5> FoldTurns(double fold_angle_deg) {
  const double angle = fold_angle_deg * std::numbers::pi / 180.0;
  // Rotations in the turtle's own frame, applied on the right: R' = R * turn.
  const Eigen::Vector3d l_axis = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d n_axis = Eigen::Vector3d::UnitZ();
  return {
      Eigen::Matrix3d::Identity(),
      Eigen::AngleAxisd(-angle, l_axis).toRotationMatrix(),  // Up: f towards +n.
      Eigen::AngleAxisd(angle, l_axis).toRotationMatrix(),   // Down: f towards -n.
      Eigen::AngleAxisd(angle, n_axis).toRotationMatrix(),   // Left: f towards +l.
      Eigen::AngleAxisd(-angle, n_axis).toRotationMatrix(),  // Right: f towards -l.
  };
}

FoldedRibbon FoldRibbon(const FoldPattern& pattern, std::uint32_t motor_spacing,
                        const FoldingConfig& folding) {
  const double length = folding.segment_length_m;
  const std::array<Eigen::Matrix3d, 5> turn = FoldTurns(folding.fold_angle_deg);

  FoldedRibbon ribbon;
  ribbon.motor_spacing = motor_spacing;
  ribbon.half_extents =
      Eigen::Vector3d(length, folding.segment_width_m, folding.segment_thickness_m) / 2.0;
  ribbon.segments.reserve(pattern.size());
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  for (std::uint32_t p = 0; p < pattern.size(); ++p) {
    if (pattern[p] != Fold::kNone) {
      frame = frame * turn[static_cast<std::size_t>(pattern[p])];
    }
    if (p > 0 && p % motor_spacing == 0) {
      ribbon.motors.push_back(Motor{p, start, frame.col(1)});
    }
    const Eigen::Vector3d feed = frame.col(0);
    ribbon.segments.push_back(SegmentBox{start + feed * (length / 2.0), frame, p / motor_spacing});
    start += feed * length;
  }
  return ribbon;
}

}  // namespace ribo
