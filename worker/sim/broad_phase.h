// BroadPhase: which box pairs, and which boxes and the ground, are worth asking ODE's narrow
// phase about at one step. Bounding boxes of whole parts first, then of the boxes of parts whose
// bounds meet, within the contact rule (which depends on the boxes in the folded pose alone, so its
// pairs are listed once, when the robot is built). Pure: bounds in, pairs out; no ODE, no
// allocation once the output vectors have grown to their working size.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "worker/sim/body_plan.h"
#include "worker/sim/contact_rule.h"

namespace ribo {

// An axis-aligned bounding box in ODE's layout: min x, max x, min y, max y, min z, max z.
using Aabb = std::array<double, 6>;

class BroadPhase {
 public:
  // `boxes` as PlanBoxes returns them, and the rule made from them: pairs it gives no contacts
  // are never listed.
  BroadPhase(const std::vector<PartBox>& boxes, const ContactRule& rule);

  // Boxes whose bounds reach down to ground_z (plus a margin that covers rounding), in order.
  void FindGrounded(std::span<const Aabb> bounds, double ground_z,
                    std::vector<std::uint32_t>* out) const;

  // Pairs (i < j) of boxes that may touch under the contact rule and whose bounds overlap,
  // in a fixed order.
  void FindPairs(std::span<const Aabb> bounds,
                 std::vector<std::pair<std::uint32_t, std::uint32_t>>* out);

 private:
  std::vector<std::uint32_t> part_begin_;  // Boxes of part p: [part_begin_[p], part_begin_[p+1]).
  // The box pairs the collision rule allows, part pair by part pair (p < q, in order), each in
  // the order of the boxes: those of the k-th part pair are [rule_begin_[k], rule_begin_[k+1]).
  std::vector<std::pair<std::uint32_t, std::uint32_t>> rule_pairs_;
  std::vector<std::size_t> rule_begin_;
  std::vector<Aabb> part_bounds_;  // Scratch.
};

bool Overlaps(const Aabb& a, const Aabb& b);

}  // namespace ribo
