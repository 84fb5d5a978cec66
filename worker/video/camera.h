// Camera: where a video frame is seen from. The report's 3D view frames a robot from the front
// right and above, 40 degrees of vertical field, at a distance set by the robot's size
// (master/report/web/viewer.js); a video starts with that view and then keeps the robot in it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ribo {

struct Camera {
  Eigen::Vector3d eye = Eigen::Vector3d(0, -10, 6);
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double vertical_fov_deg = 40;
  double near_m = 0.1;
};

// World points (z up) in the camera's frame: x right, y up, looking along -z.
class ViewTransform {
 public:
  explicit ViewTransform(const Camera& camera);
  Eigen::Vector3d operator()(const Eigen::Vector3d& world) const {
    return rotation_ * (world - eye_);
  }

 private:
  Eigen::Matrix3d rotation_;  // Rows: right, up, backward.
  Eigen::Vector3d eye_;
};

// One point so; a ViewTransform for many.
Eigen::Vector3d ToView(const Camera& camera, const Eigen::Vector3d& world);

// The 3D view's first camera for a robot within `bounds`: aimed at their centre from
// centre + (0.6, -1.0, 0.6) * max(diagonal, 5 m). An empty box counts as 2 m x 2 m x 1 m.
Camera ViewerFraming(Eigen::AlignedBox3d bounds);

// The viewer's direction of view, from as near as lets every corner of `bounds` lie within 90%
// of a frame of this aspect (width / height), and never nearer than 1 m: one view of a whole
// walk.
Camera FramingToFit(const Eigen::AlignedBox3d& bounds, double aspect);

// The camera of a video: the first frame's framing, its target then following the robot's
// centre over the ground (x, y) with a lag of `lag_s` seconds of simulated time, so that a
// robot's shaking does not shake the picture. Height and viewing direction stay.
class FollowCamera {
 public:
  FollowCamera(const Eigen::AlignedBox3d& first_bounds, double lag_s);

  // The camera for the robot within `bounds`, `elapsed_s` simulated seconds after the last call.
  Camera Next(const Eigen::AlignedBox3d& bounds, double elapsed_s);

 private:
  Camera camera_;
  double lag_s_;
};

}  // namespace ribo
