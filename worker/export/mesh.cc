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
      mesh.vertices.push_back(scale *
                              (box.center + box.axes * sign.cwiseProduct(box.half_extents)));
    }
    // A left-handed frame mirrors the box: the winding flips with it.
    const bool mirrored = box.axes.determinant() < 0;
    for (auto triangle : kBoxTriangles) {
      if (mirrored) std::swap(triangle[1], triangle[2]);
      mesh.triangles.push_back({first + triangle[0], first + triangle[1], first + triangle[2]});
    }
    mesh.shells.push_back({box.first_segment, box.last_segment});
  }
  return mesh;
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
    out += "o box" + std::to_string(s) + "_segments_" + std::to_string(shell.first_segment) + "_" +
           std::to_string(shell.last_segment) + "\n";
    for (std::size_t v = kVerticesPerBox * s; v < kVerticesPerBox * (s + 1); ++v) {
      out += "v";
      for (int i = 0; i < 3; ++i) {
        out += " ";
        AppendNumber(mesh.vertices[v][i], &out);
      }
      out += "\n";
    }
    for (std::size_t t = kTrianglesPerBox * s; t < kTrianglesPerBox * (s + 1); ++t) {
      out += "f";
      for (std::uint32_t index : mesh.triangles[t]) out += " " + std::to_string(index + 1);
      out += "\n";
    }
  }
  return out;
}

}  // namespace ribo
