// ReplayScene: a recorded replay (ribo.v1.Trajectory) drawn as the report's 3D view draws it
// (master/report/web/viewer.js): the same background, ground grid (1 m squares), terrain,
// grey boxes with dark edges, red motor spheres, and lights, so that a video looks like the
// page. Pure: a trajectory in, pixels out.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <vector>

#include "ribo/v1/ribo.pb.h"
#include "worker/video/camera.h"
#include "worker/video/raster.h"

namespace ribo {

class ReplayScene {
 public:
  explicit ReplayScene(const ::ribo::v1::Trajectory& trajectory);

  std::size_t frames() const { return frames_.size(); }

  // The world box around the robot (its boxes and motor spheres) in a frame, as the 3D view
  // measures it to place its camera. REQUIRES: frame < frames().
  Eigen::AlignedBox3d RobotBounds(std::size_t frame) const;

  // `frame` seen by `camera`, `width` x `height` pixels, each averaged from supersample^2
  // samples. REQUIRES: frame < frames(); width, height, supersample > 0.
  Image Render(std::size_t frame, const Camera& camera, int width, int height,
               int supersample) const;

 private:
  struct Face {
    Eigen::Vector3d a, b, c;
    Eigen::Vector3d albedo;  // Linear RGB.
  };
  struct Edge {
    Eigen::Vector3d a, b;
    Rgb colour;
  };
  struct Lit {
    Eigen::Vector3d a, b, c;
    Rgb colour_a, colour_b, colour_c;
  };
  struct Body {
    std::vector<Face> faces;  // In the body's frame.
    std::vector<Edge> edges;
    std::vector<Eigen::Vector3d> corners;  // Of its boxes' and spheres' own bounds.
  };
  struct Pose {
    Eigen::Vector3d position;
    Eigen::Quaterniond orientation;
  };

  Pose PoseOf(std::size_t frame, std::size_t body) const;

  std::vector<Body> bodies_;
  std::vector<std::vector<double>> frames_;  // 7 numbers per body each.
  std::vector<Lit> ground_faces_;            // The terrain, lit once: it does not move.
  std::vector<Edge> ground_lines_;           // The grid.
};

}  // namespace ribo
