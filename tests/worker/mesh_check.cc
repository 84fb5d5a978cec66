// STL and OBJ readers and the closed-and-oriented check.
#include "tests/worker/mesh_check.h"

#include <Eigen/Geometry>
#include <bit>
#include <cstdint>
#include <cstring>
#include <map>
#include <sstream>
#include <utility>

namespace ribo::testing {
namespace {

std::uint32_t LittleEndian(const std::string& bytes, std::size_t at, int size) {
  std::uint32_t value = 0;
  for (int i = size - 1; i >= 0; --i) {
    value = (value << 8) | static_cast<unsigned char>(bytes[at + static_cast<std::size_t>(i)]);
  }
  return value;
}

Eigen::Vector3d ReadVector(const std::string& bytes, std::size_t at) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    v[i] = std::bit_cast<float>(LittleEndian(bytes, at + 4 * static_cast<std::size_t>(i), 4));
  }
  return v;
}

std::string Describe(const Eigen::Vector3d& v) {
  std::ostringstream out;
  out << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return out.str();
}

}  // namespace

std::optional<std::string> ParseBinaryStl(const std::string& bytes, std::string* header,
                                          std::vector<MeshTriangle>* triangles) {
  if (bytes.size() < 84) return "STL shorter than its 84-byte preamble";
  *header = bytes.substr(0, 80);
  const std::uint32_t count = LittleEndian(bytes, 80, 4);
  if (bytes.size() != 84 + 50 * static_cast<std::size_t>(count)) {
    return "STL of " + std::to_string(bytes.size()) + " bytes for " + std::to_string(count) +
           " triangles";
  }
  triangles->clear();
  for (std::size_t t = 0; t < count; ++t) {
    const std::size_t at = 84 + 50 * t;
    MeshTriangle triangle;
    triangle.normal = ReadVector(bytes, at);
    for (std::size_t k = 0; k < 3; ++k) triangle.v[k] = ReadVector(bytes, at + 12 + 12 * k);
    if (LittleEndian(bytes, at + 48, 2) != 0)
      return "nonzero attribute on triangle " + std::to_string(t);
    triangles->push_back(triangle);
  }
  return std::nullopt;
}

std::optional<std::string> ParseObj(const std::string& text, std::vector<MeshShell>* shells) {
  std::istringstream lines(text);
  std::string line;
  std::vector<Eigen::Vector3d> vertices;
  shells->clear();
  int number = 0;
  while (std::getline(lines, line)) {
    ++number;
    std::istringstream in(line);
    std::string tag;
    in >> tag;
    if (tag.empty() || tag[0] == '#') continue;
    if (tag == "o") {
      shells->emplace_back();
    } else if (tag == "v") {
      Eigen::Vector3d v;
      if (!(in >> v.x() >> v.y() >> v.z())) return "line " + std::to_string(number) + ": bad v";
      vertices.push_back(v);
    } else if (tag == "f") {
      std::array<std::size_t, 3> index{};
      std::string extra;
      if (shells->empty() || !(in >> index[0] >> index[1] >> index[2]) || (in >> extra)) {
        return "line " + std::to_string(number) + ": expected a triangle inside an object";
      }
      MeshTriangle triangle;
      for (std::size_t k = 0; k < 3; ++k) {
        if (index[k] < 1 || index[k] > vertices.size()) {
          return "line " + std::to_string(number) + ": vertex index out of range";
        }
        triangle.v[k] = vertices[index[k] - 1];
      }
      shells->back().push_back(triangle);
    } else {
      return "line " + std::to_string(number) + ": unexpected '" + tag + "'";
    }
  }
  return std::nullopt;
}

std::vector<MeshShell> SplitShells(const std::vector<MeshTriangle>& triangles,
                                   std::size_t per_shell) {
  std::vector<MeshShell> shells;
  for (std::size_t t = 0; t < triangles.size(); t += per_shell) {
    const std::size_t end = std::min(triangles.size(), t + per_shell);
    shells.emplace_back(triangles.begin() + static_cast<std::ptrdiff_t>(t),
                        triangles.begin() + static_cast<std::ptrdiff_t>(end));
  }
  return shells;
}

std::optional<std::string> CheckClosedOutward(const MeshShell& shell) {
  if (shell.empty()) return "empty shell";
  std::map<std::array<double, 3>, int> ids;
  const auto id = [&ids](const Eigen::Vector3d& v) {
    const std::array<double, 3> key = {v.x(), v.y(), v.z()};
    return ids.emplace(key, static_cast<int>(ids.size())).first->second;
  };
  std::map<std::pair<int, int>, int> directed;
  for (std::size_t t = 0; t < shell.size(); ++t) {
    const std::array<int, 3> v = {id(shell[t].v[0]), id(shell[t].v[1]), id(shell[t].v[2])};
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) {
      return "triangle " + std::to_string(t) + " is degenerate";
    }
    for (int k = 0; k < 3; ++k) ++directed[{v[k], v[(k + 1) % 3]}];
  }
  for (const auto& [edge, count] : directed) {
    if (count != 1) return "a directed edge appears " + std::to_string(count) + " times";
    const auto reverse = directed.find({edge.second, edge.first});
    if (reverse == directed.end()) return "an edge with no neighbour: the shell is open";
  }
  const double volume = SignedVolume(shell);
  if (!(volume > 0)) return "signed volume " + std::to_string(volume) + ": oriented inward";
  return std::nullopt;
}

std::optional<std::string> CheckFacetNormals(const std::vector<MeshTriangle>& triangles) {
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const MeshTriangle& tri = triangles[t];
    const Eigen::Vector3d n = (tri.v[1] - tri.v[0]).cross(tri.v[2] - tri.v[0]).normalized();
    if (std::abs(tri.normal.norm() - 1) > 1e-5 || n.dot(tri.normal) < 1 - 1e-5) {
      return "triangle " + std::to_string(t) + ": stored normal " + Describe(tri.normal) +
             ", right-hand rule " + Describe(n);
    }
  }
  return std::nullopt;
}

double SignedVolume(const MeshShell& shell) {
  if (shell.empty()) return 0;
  const Eigen::Vector3d origin = shell.front().v[0];  // Near the shell, for precision.
  double six_volume = 0;
  for (const MeshTriangle& t : shell) {
    six_volume += (t.v[0] - origin).dot((t.v[1] - origin).cross(t.v[2] - origin));
  }
  return six_volume / 6;
}

}  // namespace ribo::testing
