#include "worker/video/camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ribo {

ViewTransform::ViewTransform(const Camera& camera) : eye_(camera.eye) {
  const Eigen::Vector3d forward = (camera.target - camera.eye).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  rotation_.row(0) = right;
  rotation_.row(1) = up;
  rotation_.row(2) = -forward;
}

Eigen::Vector3d ToView(const Camera& camera, const Eigen::Vector3d& world) {
  return ViewTransform(camera)(world);
}

Camera ViewerFraming(Eigen::AlignedBox3d bounds) {
  if (bounds.isEmpty())
    bounds = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 1));
  const Eigen::Vector3d centre = bounds.center();
  const double size = std::max(bounds.diagonal().norm(), 5.0);
  Camera camera;
  camera.target = centre;
  camera.eye = centre + size * Eigen::Vector3d(0.6, -1.0, 0.6);
  return camera;
}

Camera FramingToFit(const Eigen::AlignedBox3d& bounds, double aspect) {
  Camera camera = ViewerFraming(bounds);
  if (bounds.isEmpty()) return camera;
  const Eigen::Vector3d centre = bounds.center();
  const Eigen::Vector3d direction = Eigen::Vector3d(0.6, -1.0, 0.6).normalized();
  const double half_height = std::tan(0.5 * camera.vertical_fov_deg * std::numbers::pi / 180.0);
  const auto fits = [&](double distance) {
    camera.eye = centre + distance * direction;
    const ViewTransform view(camera);
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d v =
          view(bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(k)));
      const double depth = -v.z();
      if (depth < camera.near_m) return false;
      if (std::abs(v.x()) > 0.9 * aspect * half_height * depth) return false;
      if (std::abs(v.y()) > 0.9 * half_height * depth) return false;
    }
    return true;
  };
  // Bisection between a distance that fits and one that does not.
  double near = 0.5;
  double far = 1.0;
  while (!fits(far) && far < 1e6) far *= 2;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (near + far);
    (fits(mid) ? far : near) = mid;
  }
  fits(std::max(far, 1.0));
  return camera;
}

FollowCamera::FollowCamera(const Eigen::AlignedBox3d& first_bounds, double lag_s)
    : camera_(ViewerFraming(first_bounds)), lag_s_(lag_s) {}

Camera FollowCamera::Next(const Eigen::AlignedBox3d& bounds, double elapsed_s) {
  if (bounds.isEmpty()) return camera_;
  const double share = lag_s_ > 0 ? 1.0 - std::exp(-elapsed_s / lag_s_) : 1.0;
  Eigen::Vector3d move = share * (bounds.center() - camera_.target);
  move.z() = 0;
  camera_.target += move;
  camera_.eye += move;
  return camera_;
}

}  // namespace ribo
