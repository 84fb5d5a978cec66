// The printer's turtle: composing fold rotations along the ribbon.
#include "common/ribbon/geometry.h"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <numbers>

namespace ribo {

std::array<Eigen::Matrix3d, 5> FoldTurns(double fold_angle_deg, FoldGeometry geometry) {
  const double angle = fold_angle_deg * std::numbers::pi / 180.0;
  // Rotations in the turtle's own frame, applied on the right: R' = R * turn.
  const Eigen::Vector3d f_axis = Eigen::Vector3d::UnitX();
  const Eigen::Vector3d l_axis = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d n_axis = Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d up = Eigen::AngleAxisd(-angle, l_axis).toRotationMatrix();
  const Eigen::Matrix3d down = Eigen::AngleAxisd(angle, l_axis).toRotationMatrix();
  if (geometry == FoldGeometry::kPerpendicular) {
    return {
        Eigen::Matrix3d::Identity(),
        up,
        down,
        Eigen::AngleAxisd(angle, n_axis).toRotationMatrix(),   // Left: f towards +l.
        Eigen::AngleAxisd(-angle, n_axis).toRotationMatrix(),  // Right: f towards -l.
    };
  }
  // A crease along a diagonal folds the next segment out of the plane towards +n, as up does,
  // and so sideways: f goes to (1 + cos a)/2 f +- (1 - cos a)/2 l + sin(a)/sqrt 2 n.
  const Eigen::Vector3d left_crease = (f_axis + l_axis).normalized();
  const Eigen::Vector3d right_crease = (f_axis - l_axis).normalized();
  return {
      Eigen::Matrix3d::Identity(),
      up,
      down,
      Eigen::AngleAxisd(-angle, left_crease).toRotationMatrix(),  // Left: f towards +l, +n.
      Eigen::AngleAxisd(angle, right_crease).toRotationMatrix(),  // Right: f towards -l, +n.
  };
}

FoldedRibbon FoldRibbon(const FoldPattern& pattern, std::uint32_t motor_spacing,
                        const FoldingConfig& folding) {
  const double length = folding.segment_length_m;
  const std::array<Eigen::Matrix3d, 5> turn = FoldTurns(folding.fold_angle_deg, folding.geometry);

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
