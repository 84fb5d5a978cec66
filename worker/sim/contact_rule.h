// ContactRule: which pairs of a built robot's boxes make contacts during simulation, and of
// what kind (docs/model.md "Collisions"). Decided once, from the boxes in the folded pose,
// before the first step; pure: boxes and settings in, answers out.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "common/ribbon/ribbon_config.h"
#include "common/sim/physics_config.h"
#include "worker/sim/body_plan.h"

namespace ribo {

enum class PairContact : std::uint8_t {
  kNone,      // The pair never makes contacts.
  kFull,      // Contacts with the world's error correction, which pushes penetration apart.
  kUnpushed,  // Contacts without error correction (ERP 0): no deeper, never pushed apart.
};

class ContactRule {
 public:
  // `boxes` as PlanBoxes returns them, in the folded pose. A pair overlaps when the boxes
  // interpenetrate by more than `overlap_tolerance_m` (the fold check's test).
  ContactRule(std::span<const PartBox> boxes, CollisionMode collisions, PartContacts reading,
              double overlap_tolerance_m);

  // Whether parts make any contacts with each other at all.
  bool parts_collide() const { return parts_collide_; }

  // How boxes `a` and `b` (of the boxes the rule was made from) make contacts.
  PairContact Between(const PartBox& a, const PartBox& b) const;

  // The box pairs of different parts that overlap in the folded pose, as the first segments of
  // the two boxes (earlier first), sorted. Only found under the readings that use them.
  const std::vector<std::pair<std::uint32_t, std::uint32_t>>& overlapping() const {
    return overlapping_;
  }

 private:
  PartContacts reading_;
  bool parts_collide_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> overlapping_;
};

}  // namespace ribo
