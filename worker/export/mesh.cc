// Boxes to shells, shells to STL and OBJ bytes.
#include "worker/export/mesh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <bit>
#include <charconv>

namespace ribo {
namespace {

// Corner i of a box is at (+-1, +-1, +-1) half extents, bit 0 for x, 1 for y, 2 for z set for +.
// Each face as two triangles, counter-clockwise seen from outside.
constexpr std::array<std::array<std::uint32_t, 3>, kTrianglesPerBox> kBoxTriangles = {{
    {0, 2, 3},
    {0, 3, 1},  // -z
    {4, 5, 7},
    {4, 7, 6},  // +z
    {0, 1, 5},
    {0, 5, 4},  // -y
    {2, 6, 7},
    {2, 7, 3},  // +y
    {0, 4, 6},
    {0, 6, 2},  // -x
    {1, 3, 7},
    {1, 7, 5},  // +x
}};

void AppendLittleEndian(std::uint32_t value, int bytes, std::string* out) {
  for (int i = 0; i < bytes; ++i) out->push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

void AppendFloats(const Eigen::Vector3d& v, std::string* out) {
  for (int i = 0; i < 3; ++i) {
    AppendLittleEndian(std::bit_cast<std::uint32_t>(static_cast<float>(v[i])), 4, out);
  }
}

// Shortest text that reads back as the same double.
void AppendNumber(double value, std::string* out) {
  std::array<char, 32> buffer{};
  const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  out->append(buffer.data(), result.ptr);
}

}  // namespace

TriangleMesh BoxesToMesh(const std::vector<PartBox>& boxes, double scale) {
  TriangleMesh mesh;
  mesh.vertices.reserve(kVerticesPerBox * boxes.size());
  mesh.triangles.reserve(kTrianglesPerBox * boxes.size());
  for (const PartBox& box : boxes) {
    const auto first = static_cast<std::uint32_t>(mesh.vertices.size());
    for (std::uint32_t corner = 0; corner < kVerticesPerBox; ++corner) {
      const Eigen::Vector3d sign((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1,
                                 (corner & 4) ? 1 : -1);
      mesh.vertices.emplace_back(scale *
                                 (box.center + box.axes * sign.cwiseProduct(box.half_extents)));
    }
    // A left-handed frame mirrors the box: the winding flips with it.
    const bool mirrored = box.axes.determinant() < 0;
    for (auto triangle : kBoxTriangles) {
      if (mirrored) std::swap(triangle[1], triangle[2]);
      mesh.triangles.push_back({first + triangle[0], first + triangle[1], first + triangle[2]});
    }
    mesh.shells.push_back({box.first_segment, box.last_segment, first, kVerticesPerBox,
                           static_cast<std::uint32_t>(mesh.triangles.size()) - kTrianglesPerBox,
                           kTrianglesPerBox, false});
  }
  return mesh;
}

namespace {

// A solid whose top is the grid of heights `top` (n_x by n_y samples at x0 + i dx, y0 + j dy,
// row by row along y) and whose bottom is flat at z = bottom: top and bottom grids, walls
// around. Counter-clockwise from outside.
void AddGridSolid(const std::vector<double>& top, std::uint32_t nx, std::uint32_t ny, double x0,
                  double y0, double dx, double dy, double bottom, double scale,
                  TriangleMesh* mesh) {
  TriangleMesh::Shell shell;
  shell.terrain = true;
  shell.first_vertex = static_cast<std::uint32_t>(mesh->vertices.size());
  shell.first_triangle = static_cast<std::uint32_t>(mesh->triangles.size());
  const std::uint32_t base = shell.first_vertex;
  const std::uint32_t layer = nx * ny;
  for (const bool upper : {true, false}) {
    for (std::uint32_t j = 0; j < ny; ++j) {
      for (std::uint32_t i = 0; i < nx; ++i) {
        mesh->vertices.emplace_back(
            scale * Eigen::Vector3d(x0 + i * dx, y0 + j * dy, upper ? top[j * nx + i] : bottom));
      }
    }
  }
  const auto at = [&](std::uint32_t i, std::uint32_t j, bool upper) {
    return base + (upper ? 0 : layer) + j * nx + i;
  };
  for (std::uint32_t j = 0; j + 1 < ny; ++j) {
    for (std::uint32_t i = 0; i + 1 < nx; ++i) {
      const std::uint32_t a = at(i, j, true);
      const std::uint32_t b = at(i + 1, j, true);
      const std::uint32_t c = at(i + 1, j + 1, true);
      const std::uint32_t d = at(i, j + 1, true);
      mesh->triangles.push_back({a, b, c});  // Seen from above.
      mesh->triangles.push_back({a, c, d});
      const std::uint32_t e = a + layer;
      const std::uint32_t f = b + layer;
      const std::uint32_t g = c + layer;
      const std::uint32_t h = d + layer;
      mesh->triangles.push_back({e, g, f});  // Seen from below.
      mesh->triangles.push_back({e, h, g});
    }
  }
  // Walls: along the boundary counter-clockwise seen from above, each edge p -> q with the solid
  // on its left, so the outward side is on its right.
  std::vector<std::pair<std::uint32_t, std::uint32_t>> ring;
  for (std::uint32_t i = 0; i + 1 < nx; ++i) ring.emplace_back(at(i, 0, true), at(i + 1, 0, true));
  for (std::uint32_t j = 0; j + 1 < ny; ++j)
    ring.emplace_back(at(nx - 1, j, true), at(nx - 1, j + 1, true));
  for (std::uint32_t i = nx - 1; i > 0; --i)
    ring.emplace_back(at(i, ny - 1, true), at(i - 1, ny - 1, true));
  for (std::uint32_t j = ny - 1; j > 0; --j) ring.emplace_back(at(0, j, true), at(0, j - 1, true));
  for (const auto& [p, q] : ring) {
    mesh->triangles.push_back({p, p + layer, q + layer});
    mesh->triangles.push_back({p, q + layer, q});
  }
  shell.vertex_count = static_cast<std::uint32_t>(mesh->vertices.size()) - shell.first_vertex;
  shell.triangle_count = static_cast<std::uint32_t>(mesh->triangles.size()) - shell.first_triangle;
  mesh->shells.push_back(shell);
}

}  // namespace

void AddTerrainToMesh(const Terrain& terrain, double x0, double x1, double y0, double y1,
                      double margin_m, double base_m, double scale, TriangleMesh* mesh) {
  const TerrainConfig& c = terrain.config();
  if (c.kind == TerrainKind::kRough) {
    const std::uint32_t n = terrain.samples_per_side();
    const double cell = c.rough_cell_m;
    const double half = (n - 1) * cell / 2.0;
    AddGridSolid(terrain.heights(), n, n, -half, -half, cell, cell, -base_m, scale, mesh);
  }
  if (c.kind == TerrainKind::kSteps) {
    const double ylo = y0 - margin_m;
    const double yhi = y1 + margin_m;
    for (const StepBox& step : terrain.steps()) {
      if (step.x_end < x0 - margin_m) continue;  // Behind the robot.
      const double begin = std::max(step.x_begin, x0 - margin_m);
      const double end = std::min(step.x_end, x1 + margin_m);
      if (begin >= end) break;
      // A block is a grid solid of 2 x 2 samples.
      AddGridSolid(std::vector<double>(4, step.top), 2, 2, begin, ylo, end - begin, yhi - ylo,
                   -base_m, scale, mesh);
    }
  }
}

Eigen::Vector3d FacetNormal(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            const Eigen::Vector3d& c) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double length = n.norm();
  return length > 0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d::Zero();
}

std::string BinaryStl(const TriangleMesh& mesh, std::string_view header) {
  constexpr std::size_t kHeaderBytes = 80;
  constexpr std::size_t kTriangleBytes = 50;
  std::string out(header.substr(0, kHeaderBytes));
  out.resize(kHeaderBytes, ' ');
  out.reserve(kHeaderBytes + 4 + kTriangleBytes * mesh.triangles.size());
  AppendLittleEndian(static_cast<std::uint32_t>(mesh.triangles.size()), 4, &out);
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    const Eigen::Vector3d& b = mesh.vertices[t[1]];
    const Eigen::Vector3d& c = mesh.vertices[t[2]];
    AppendFloats(FacetNormal(a, b, c), &out);
    AppendFloats(a, &out);
    AppendFloats(b, &out);
    AppendFloats(c, &out);
    AppendLittleEndian(0, 2, &out);  // Attribute byte count.
  }
  return out;
}

std::string ObjText(const TriangleMesh& mesh, std::string_view comment) {
  std::string out = "# ";
  out.append(comment);
  out += "\n";
  for (std::size_t s = 0; s < mesh.shells.size(); ++s) {
    const TriangleMesh::Shell& shell = mesh.shells[s];
    out += shell.terrain
               ? "o terrain" + std::to_string(s) + "\n"
               : "o box" + std::to_string(s) + "_segments_" + std::to_string(shell.first_segment) +
                     "_" + std::to_string(shell.last_segment) + "\n";
    for (std::size_t v = shell.first_vertex; v < shell.first_vertex + shell.vertex_count; ++v) {
      out += "v";
      for (int i = 0; i < 3; ++i) {
        out += " ";
        AppendNumber(mesh.vertices[v][i], &out);
      }
      out += "\n";
    }
    for (std::size_t t = shell.first_triangle; t < shell.first_triangle + shell.triangle_count;
         ++t) {
      out += "f";
      for (std::uint32_t index : mesh.triangles[t]) out += " " + std::to_string(index + 1);
      out += "\n";
    }
  }
  return out;
}

}  // namespace ribo
