// Separating axis test for two oriented boxes (Gottschalk's formulation, in a's frame).
#include "common/ribbon/box_overlap.h"

#include <cmath>

namespace ribo {

bool BoxesOverlap(const OrientedBox& a, const OrientedBox& b, double tolerance) {
  constexpr double kParallel = 1e-9;  // |a_i x b_j|^2 below this: edges are parallel.
  const Eigen::Matrix3d r = a.axes.transpose() * b.axes;  // b's axes in a's frame.
  const Eigen::Matrix3d abs_r = r.cwiseAbs();
  const Eigen::Vector3d t = a.axes.transpose() * (b.center - a.center);
  const Eigen::Vector3d& ea = a.half_extents;
  const Eigen::Vector3d& eb = b.half_extents;

  // Axes of a.
  for (int i = 0; i < 3; ++i) {
    const double rb = eb.dot(abs_r.row(i));
    if (std::fabs(t[i]) >= ea[i] + rb - tolerance) return false;
  }
  // Axes of b.
  for (int j = 0; j < 3; ++j) {
    const double ra = ea.dot(abs_r.col(j));
    if (std::fabs(t.dot(r.col(j))) >= ra + eb[j] - tolerance) return false;
  }
  // Cross products a_i x b_j; their length is sin of the angle between the edges.
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3;
    const int i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3;
      const int j2 = (j + 2) % 3;
      const double sin2 = 1.0 - r(i, j) * r(i, j);
      if (sin2 < kParallel) continue;
      const double ra = ea[i1] * abs_r(i2, j) + ea[i2] * abs_r(i1, j);
      const double rb = eb[j1] * abs_r(i, j2) + eb[j2] * abs_r(i, j1);
      const double dist = std::fabs(t[i2] * r(i1, j) - t[i1] * r(i2, j));
      if (dist >= ra + rb - tolerance * std::sqrt(sin2)) return false;
    }
  }
  return true;
}

}  // namespace ribo
