// The viewer's scene rebuilt for the raster. Lighting follows three.js's standard material
// without its specular term: linear albedo times (hemisphere + sun irradiance) / pi, in
// linear RGB, written as sRGB. Edges and the grid are unlit, as the viewer's lines are.
#include "worker/video/replay_scene.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace ribo {
namespace pb = ::ribo::v1;
namespace {

// The viewer's colours and lights (viewer.js), as hex sRGB.
constexpr std::uint32_t kBackground = 0xf4f6f8;
constexpr std::uint32_t kSegment = 0xc8ccd4;
constexpr std::uint32_t kEdge = 0x404040;
constexpr std::uint32_t kMotor = 0xd62728;
constexpr std::uint32_t kTerrain = 0xb9a98f;
constexpr std::uint32_t kGridCentre = 0x99a3ad;
constexpr std::uint32_t kGrid = 0xd5dade;
constexpr std::uint32_t kHemisphereGround = 0x8899aa;
constexpr double kHemisphereIntensity = 1.6;
constexpr double kSunIntensity = 1.6;
constexpr double kMotorRadius = 0.12;
constexpr int kGridHalfLines = 50;       // 100 m x 100 m in 1 m squares.
constexpr double kStepDrawnLength = 50;  // The top step is drawn 50 m long.
// A box's edge lies on its faces: this share of its depth in front of a face still counts as
// on it despite rounding (2 cm at 10 m; a segment is 10 cm thick, so a far side's edges stay
// hidden).
constexpr double kEdgeOnFace = 2e-3;

double ToLinear(double s) { return s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4); }
float ToDisplay(double l) {
  l = std::clamp(l, 0.0, 1.0);
  return static_cast<float>(l <= 0.0031308 ? 12.92 * l : 1.055 * std::pow(l, 1 / 2.4) - 0.055);
}

Rgb Display(std::uint32_t hex) {
  return {static_cast<float>((hex >> 16) & 0xff) / 255.0F,
          static_cast<float>((hex >> 8) & 0xff) / 255.0F, static_cast<float>(hex & 0xff) / 255.0F};
}

Eigen::Vector3d Linear(std::uint32_t hex) {
  const Rgb c = Display(hex);
  return {ToLinear(c.r), ToLinear(c.g), ToLinear(c.b)};
}

// Irradiance-weighted colour of a surface with this (unit, world) normal.
Rgb Shade(const Eigen::Vector3d& albedo, const Eigen::Vector3d& normal) {
  static const Eigen::Vector3d sun = Eigen::Vector3d(20, -30, 40).normalized();
  static const Eigen::Vector3d ground = Linear(kHemisphereGround);
  // The viewer's hemisphere light keeps three.js's default direction, +y (three's up), not the
  // scene's z: so its sky side faces +y here too.
  const double up = 0.5 * normal.y() + 0.5;
  const Eigen::Vector3d sky_light =
      kHemisphereIntensity * (ground + up * (Eigen::Vector3d::Ones() - ground));
  const Eigen::Vector3d light =
      sky_light + Eigen::Vector3d::Constant(kSunIntensity * std::max(0.0, normal.dot(sun)));
  const Eigen::Vector3d c = albedo.cwiseProduct(light) / std::numbers::pi;
  return {ToDisplay(c.x()), ToDisplay(c.y()), ToDisplay(c.z())};
}

Eigen::Vector3d Normal(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       const Eigen::Vector3d& c) {
  return (b - a).cross(c - a).normalized();
}

Eigen::Vector3d Vector(const google::protobuf::RepeatedField<double>& v, int at = 0) {
  return v.size() >= at + 3 ? Eigen::Vector3d(v[at], v[at + 1], v[at + 2])
                            : Eigen::Vector3d::Zero();
}

// A box's 8 corners: corner k has +half along axis i where bit i of k is set.
std::array<Eigen::Vector3d, 8> BoxCorners(const Eigen::Matrix3d& axes,
                                          const Eigen::Vector3d& centre,
                                          const Eigen::Vector3d& half) {
  std::array<Eigen::Vector3d, 8> corners;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d local((k & 1) ? half.x() : -half.x(), (k & 2) ? half.y() : -half.y(),
                                (k & 4) ? half.z() : -half.z());
    corners[static_cast<std::size_t>(k)] = axes * local + centre;
  }
  return corners;
}

// A box's 12 outward triangles, and its 12 edges.
template <class AddFace, class AddEdge>
void AddBox(const std::array<Eigen::Vector3d, 8>& c, AddFace add_face, AddEdge add_edge) {
  // Faces as corner quads, counter-clockwise seen from outside (for a right-handed box).
  static constexpr int kQuads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                                       {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (const auto& q : kQuads) {
    add_face(c[q[0]], c[q[1]], c[q[2]]);
    add_face(c[q[0]], c[q[2]], c[q[3]]);
  }
  for (int k = 0; k < 8; ++k) {
    for (int bit = 1; bit < 8; bit <<= 1) {
      if (!(k & bit))
        add_edge(c[static_cast<std::size_t>(k)], c[static_cast<std::size_t>(k | bit)]);
    }
  }
}

}  // namespace

ReplayScene::ReplayScene(const pb::Trajectory& trajectory) {
  const Eigen::Vector3d segment = Linear(kSegment);
  for (const pb::TrajectoryBody& body : trajectory.bodies()) {
    Body& out = bodies_.emplace_back();
    for (const pb::TrajectoryBox& box : body.boxes()) {
      Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
      if (box.rotation_size() == 9) {
        for (int r = 0; r < 3; ++r) {
          for (int c = 0; c < 3; ++c) axes(r, c) = box.rotation(3 * r + c);
        }
      }
      const auto corners = BoxCorners(axes, Vector(box.center()), 0.5 * Vector(box.size()));
      // A left-handed rotation (a mirror) turns the faces inside out: flip their order back.
      const bool mirrored = axes.determinant() < 0;
      AddBox(
          corners,
          [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
            out.faces.push_back(mirrored ? Face{a, c, b, segment} : Face{a, b, c, segment});
          },
          [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
            out.edges.push_back({a, b, Display(kEdge)});
          });
      out.corners.insert(out.corners.end(), corners.begin(), corners.end());
    }
  }
  const Eigen::Vector3d motor = Linear(kMotor);
  for (const pb::TrajectoryMotor& m : trajectory.motors()) {
    if (m.first_body() >= bodies_.size() || m.first_anchor_size() != 3) continue;
    Body& body = bodies_[m.first_body()];
    const Eigen::Vector3d centre = Vector(m.first_anchor());
    // A UV sphere of 16 segments and 12 rings, as the viewer's.
    constexpr int kSegments = 16;
    constexpr int kRings = 12;
    const auto point = [&](int i, int j) {
      const double theta = std::numbers::pi * j / kRings;
      const double phi = 2 * std::numbers::pi * i / kSegments;
      return Eigen::Vector3d(centre +
                             kMotorRadius * Eigen::Vector3d(std::sin(theta) * std::cos(phi),
                                                            std::sin(theta) * std::sin(phi),
                                                            std::cos(theta)));
    };
    for (int j = 0; j < kRings; ++j) {
      for (int i = 0; i < kSegments; ++i) {
        const Eigen::Vector3d a = point(i, j);
        const Eigen::Vector3d b = point(i, j + 1);
        const Eigen::Vector3d c = point(i + 1, j + 1);
        const Eigen::Vector3d d = point(i + 1, j);
        if (j > 0) body.faces.push_back({a, b, d, motor});
        if (j + 1 < kRings) body.faces.push_back({b, c, d, motor});
      }
    }
    const auto cube =
        BoxCorners(Eigen::Matrix3d::Identity(), centre, Eigen::Vector3d::Constant(kMotorRadius));
    body.corners.insert(body.corners.end(), cube.begin(), cube.end());
  }
  for (const pb::TrajectoryFrame& frame : trajectory.frames()) {
    frames_.emplace_back(frame.poses().begin(), frame.poses().end());
  }

  const Eigen::Vector3d terrain = Linear(kTerrain);
  if (trajectory.has_terrain()) {
    const pb::TrajectoryTerrain& t = trajectory.terrain();
    if (t.kind() == pb::ROUGH) {
      const std::size_t n = t.samples_per_side();
      if (n >= 2 && static_cast<std::size_t>(t.heights_size()) == n * n) {
        // Shaded smoothly, as the viewer's heightfield: each sample's normal the sum of its
        // triangles' (area-weighted), its colour blended across them.
        const double half = static_cast<double>(n - 1) * t.cell_m() / 2;
        const auto sample = [&](std::size_t i, std::size_t j) {
          return Eigen::Vector3d(-half + static_cast<double>(i) * t.cell_m(),
                                 -half + static_cast<double>(j) * t.cell_m(),
                                 t.heights(static_cast<int>(j * n + i)));
        };
        std::vector<std::array<std::size_t, 3>> triangles;
        for (std::size_t j = 0; j + 1 < n; ++j) {
          for (std::size_t i = 0; i + 1 < n; ++i) {
            const std::size_t a = j * n + i;
            triangles.push_back({a, a + 1, a + n + 1});
            triangles.push_back({a, a + n + 1, a + n});
          }
        }
        std::vector<Eigen::Vector3d> points(n * n);
        for (std::size_t k = 0; k < n * n; ++k) points[k] = sample(k % n, k / n);
        std::vector<Eigen::Vector3d> normals(n * n, Eigen::Vector3d::Zero());
        for (const auto& tri : triangles) {
          const Eigen::Vector3d area =
              (points[tri[1]] - points[tri[0]]).cross(points[tri[2]] - points[tri[0]]);
          for (std::size_t v : tri) normals[v] += area;
        }
        std::vector<Rgb> colours(n * n);
        for (std::size_t k = 0; k < n * n; ++k)
          colours[k] = Shade(terrain, normals[k].normalized());
        for (const auto& tri : triangles) {
          ground_faces_.push_back({points[tri[0]], points[tri[1]], points[tri[2]], colours[tri[0]],
                                   colours[tri[1]], colours[tri[2]]});
        }
      }
    } else if (t.kind() == pb::STEPS) {
      for (int k = 0; k + 2 < t.steps_size(); k += 3) {
        const double begin = t.steps(k);
        const double end = std::min(t.steps(k + 1), begin + kStepDrawnLength);
        const double top = t.steps(k + 2);
        const auto corners =
            BoxCorners(Eigen::Matrix3d::Identity(), Eigen::Vector3d((begin + end) / 2, 0, top / 2),
                       Eigen::Vector3d((end - begin) / 2, 50, top / 2));
        AddBox(
            corners,
            [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
              const Rgb lit = Shade(terrain, Normal(a, b, c));
              ground_faces_.push_back({a, b, c, lit, lit, lit});
            },
            [](const Eigen::Vector3d&, const Eigen::Vector3d&) {});
      }
    }
  }
  for (int k = -kGridHalfLines; k <= kGridHalfLines; ++k) {
    const Rgb colour = Display(k == 0 ? kGridCentre : kGrid);
    const double x = k;
    const double far = kGridHalfLines;
    ground_lines_.push_back({Eigen::Vector3d(x, -far, 0), Eigen::Vector3d(x, far, 0), colour});
    ground_lines_.push_back({Eigen::Vector3d(-far, x, 0), Eigen::Vector3d(far, x, 0), colour});
  }
}

ReplayScene::Pose ReplayScene::PoseOf(std::size_t frame, std::size_t body) const {
  const std::vector<double>& p = frames_[frame];
  if (p.size() < 7 * (body + 1)) return {Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity()};
  const double* v = &p[7 * body];
  return {Eigen::Vector3d(v[0], v[1], v[2]),
          Eigen::Quaterniond(v[3], v[4], v[5], v[6]).normalized()};
}

Eigen::AlignedBox3d ReplayScene::RobotBounds(std::size_t frame) const {
  Eigen::AlignedBox3d bounds;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const Pose pose = PoseOf(frame, b);
    for (const Eigen::Vector3d& c : bodies_[b].corners)
      bounds.extend(pose.orientation * c + pose.position);
  }
  return bounds;
}

Image ReplayScene::Render(std::size_t frame, const Camera& camera, int width, int height,
                          int supersample) const {
  Raster raster(width * supersample, height * supersample, camera.vertical_fov_deg, camera.near_m,
                Display(kBackground));
  const ViewTransform view(camera);
  for (const Lit& f : ground_faces_)
    raster.Triangle(view(f.a), view(f.b), view(f.c), f.colour_a, f.colour_b, f.colour_c);
  std::vector<Edge> edges;
  for (std::size_t b = 0; b < bodies_.size(); ++b) {
    const Pose pose = PoseOf(frame, b);
    const auto world = [&pose](const Eigen::Vector3d& local) {
      return Eigen::Vector3d(pose.orientation * local + pose.position);
    };
    for (const Face& f : bodies_[b].faces) {
      const Eigen::Vector3d a = world(f.a);
      const Eigen::Vector3d bb = world(f.b);
      const Eigen::Vector3d c = world(f.c);
      raster.Triangle(view(a), view(bb), view(c), Shade(f.albedo, Normal(a, bb, c)));
    }
    for (const Edge& e : bodies_[b].edges) edges.push_back({world(e.a), world(e.b), e.colour});
  }
  for (const Edge& e : ground_lines_) raster.Line(view(e.a), view(e.b), e.colour, supersample);
  for (const Edge& e : edges) raster.Line(view(e.a), view(e.b), e.colour, supersample, kEdgeOnFace);
  return raster.Downsampled(supersample);
}

}  // namespace ribo
