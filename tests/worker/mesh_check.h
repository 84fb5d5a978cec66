// Reading triangle meshes back from STL and OBJ bytes, and checking them as a 3D printer needs
// them: every shell closed and consistently oriented outward. For tests of the writers and of
// `ribo-worker export`.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace ribo::testing {

struct MeshTriangle {
  std::array<Eigen::Vector3d, 3> v;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // As stored in STL; zero from OBJ.
};
using MeshShell = std::vector<MeshTriangle>;

// Binary STL: the 80-byte header and the triangles in file order. Fails on a size that does not
// match the triangle count.
std::optional<std::string> ParseBinaryStl(const std::string& bytes, std::string* header,
                                          std::vector<MeshTriangle>* triangles);

// Wavefront OBJ with `o`, `v` and triangular `f` lines (1-based): one shell per `o`.
std::optional<std::string> ParseObj(const std::string& text, std::vector<MeshShell>* shells);

// Consecutive runs of `per_shell` triangles (STL keeps no shells; the writer puts each box's
// triangles together).
std::vector<MeshShell> SplitShells(const std::vector<MeshTriangle>& triangles,
                                   std::size_t per_shell);

// Why `shell` is not a closed, consistently outward-oriented surface, or nothing: vertices are
// matched by exact coordinates; each directed edge must appear exactly once and its reverse
// exactly once (so every undirected edge is in exactly two triangles, wound oppositely), no
// triangle may be degenerate, and the enclosed signed volume must be positive.
std::optional<std::string> CheckClosedOutward(const MeshShell& shell);

// Why some stored facet normal is not the unit normal of its triangle by the right-hand rule,
// or nothing.
std::optional<std::string> CheckFacetNormals(const std::vector<MeshTriangle>& triangles);

// Volume enclosed by a closed shell, positive when it is oriented outward.
double SignedVolume(const MeshShell& shell);

}  // namespace ribo::testing
