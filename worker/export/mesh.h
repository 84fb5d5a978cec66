// Triangle meshes of folded robots for 3D printing: boxes to closed, outward-oriented shells,
// and the two file formats slicers read (binary STL, Wavefront OBJ). Pure: bytes in memory.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/sim/terrain.h"
#include "worker/sim/body_plan.h"

namespace ribo {

inline constexpr std::uint32_t kVerticesPerBox = 8;
inline constexpr std::uint32_t kTrianglesPerBox = 12;

// Closed shells, each owning a run of vertices and a run of triangles: one per robot box (8 and
// 12), then any of the terrain. Shells that overlap intersect; slicers take their union.
struct TriangleMesh {
  struct Shell {
    std::uint32_t first_segment = 0;
    std::uint32_t last_segment = 0;  // Inclusive.
    std::uint32_t first_vertex = 0;
    std::uint32_t vertex_count = 0;
    std::uint32_t first_triangle = 0;
    std::uint32_t triangle_count = 0;
    bool terrain = false;  // A terrain block; the segments mean nothing.
  };
  std::vector<Eigen::Vector3d> vertices;
  // Vertex indices, counter-clockwise seen from outside: the right-hand rule gives the outward
  // normal.
  std::vector<std::array<std::uint32_t, 3>> triangles;
  std::vector<Shell> shells;
};

// Every box as a shell of 12 triangles, its coordinates multiplied by `scale` (1 for metres,
// 1000 for millimetres). REQUIRES: each box's axes are orthonormal.
TriangleMesh BoxesToMesh(const std::vector<PartBox>& boxes, double scale);

// Appends the terrain around a robot whose boxes' x-y bounds are [x0, x1] x [y0, y1], as closed
// solids standing on z = -base_m: the ROUGH heightfield (its samples joined by two triangles a
// cell on top, flat underneath) or each STEPS block, cut to `margin_m` beyond the robot's
// bounds across and along the stairs. Nothing for flat ground.
void AddTerrainToMesh(const Terrain& terrain, double x0, double x1, double y0, double y1,
                      double margin_m, double base_m, double scale, TriangleMesh* mesh);

// The unit normal of a triangle by the right-hand rule (zero for a degenerate one).
Eigen::Vector3d FacetNormal(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c);

// Binary STL: an 80-byte header holding `header` (truncated, padded with spaces), a
// little-endian uint32 triangle count, then per triangle 12 little-endian float32 (the facet
// normal, then the three vertices counter-clockwise) and a zero uint16.
std::string BinaryStl(const TriangleMesh& mesh, std::string_view header);

// Wavefront OBJ text: `comment` as a comment line, then per shell an `o` line naming its
// segments (or "terrain"), its `v` lines and its `f` lines (1-based, counter-clockwise).
std::string ObjText(const TriangleMesh& mesh, std::string_view comment);

}  // namespace ribo
