// Two-level bounding-box culling.
#include "worker/sim/broad_phase.h"

#include <algorithm>

namespace ribo {
namespace {

// dCollideBoxPlane decides contact exactly; the margin only keeps the cull from dropping a box
// whose bound and lowest corner round differently.
constexpr double kGroundMargin = 1e-6;

}  // namespace

bool Overlaps(const Aabb& a, const Aabb& b) {
  return a[0] <= b[1] && b[0] <= a[1] && a[2] <= b[3] && b[2] <= a[3] && a[4] <= b[5] &&
         b[4] <= a[5];
}

BroadPhase::BroadPhase(const std::vector<PartBox>& boxes, const ContactRule& rule) {
  for (std::uint32_t i = 0; i < boxes.size(); ++i) {
    if (i == 0 || boxes[i].part != boxes[i - 1].part) part_begin_.push_back(i);
  }
  part_begin_.push_back(static_cast<std::uint32_t>(boxes.size()));
  const std::size_t parts = part_begin_.size() - 1;
  part_bounds_.resize(parts);
  if (!rule.parts_collide()) return;
  for (std::size_t p = 0; p < parts; ++p) {
    for (std::size_t q = p + 1; q < parts; ++q) {
      rule_begin_.push_back(rule_pairs_.size());
      for (std::uint32_t i = part_begin_[p]; i < part_begin_[p + 1]; ++i) {
        for (std::uint32_t j = part_begin_[q]; j < part_begin_[q + 1]; ++j) {
          if (rule.Between(boxes[i], boxes[j]) != PairContact::kNone)
            rule_pairs_.emplace_back(i, j);
        }
      }
    }
  }
  rule_begin_.push_back(rule_pairs_.size());
}

void BroadPhase::FindGrounded(std::span<const Aabb> bounds, double ground_z,
                              std::vector<std::uint32_t>* out) const {
  out->clear();
  for (std::uint32_t i = 0; i < bounds.size(); ++i) {
    if (bounds[i][4] <= ground_z + kGroundMargin) out->push_back(i);
  }
}

void BroadPhase::FindPairs(std::span<const Aabb> bounds,
                           std::vector<std::pair<std::uint32_t, std::uint32_t>>* out) {
  out->clear();
  if (rule_pairs_.empty()) return;
  const std::size_t parts = part_bounds_.size();
  for (std::size_t p = 0; p < parts; ++p) {
    Aabb& u = part_bounds_[p];
    u = bounds[part_begin_[p]];
    for (std::uint32_t i = part_begin_[p] + 1; i < part_begin_[p + 1]; ++i) {
      for (int axis = 0; axis < 6; axis += 2) {
        u[axis] = std::min(u[axis], bounds[i][axis]);
        u[axis + 1] = std::max(u[axis + 1], bounds[i][axis + 1]);
      }
    }
  }
  std::size_t k = 0;  // The part pair (p, q), counted in order.
  for (std::size_t p = 0; p < parts; ++p) {
    for (std::size_t q = p + 1; q < parts; ++q, ++k) {
      if (!Overlaps(part_bounds_[p], part_bounds_[q])) continue;
      for (std::size_t c = rule_begin_[k]; c < rule_begin_[k + 1]; ++c) {
        const auto [i, j] = rule_pairs_[c];
        if (Overlaps(bounds[i], bounds[j])) out->push_back(rule_pairs_[c]);
      }
    }
  }
}

}  // namespace ribo
