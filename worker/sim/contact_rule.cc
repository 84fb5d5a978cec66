// The contact readings of docs/model.md "Collisions".
#include "worker/sim/contact_rule.h"

#include <algorithm>

#include "common/ribbon/box_overlap.h"

namespace ribo {
namespace {

OrientedBox AsOriented(const PartBox& box) {
  return OrientedBox{box.center, box.axes, box.half_extents};
}

std::pair<std::uint32_t, std::uint32_t> KeyOf(const PartBox& a, const PartBox& b) {
  return std::minmax(a.first_segment, b.first_segment);
}

bool UsesOverlaps(PartContacts reading) {
  return reading == PartContacts::kOverlapsIgnored || reading == PartContacts::kOverlapsUnpushed;
}

}  // namespace

ContactRule::ContactRule(std::span<const PartBox> boxes, CollisionMode collisions,
                         PartContacts reading, double overlap_tolerance_m)
    : reading_(reading),
      parts_collide_(collisions == CollisionMode::kOn && reading != PartContacts::kGroundOnly) {
  if (!parts_collide_ || !UsesOverlaps(reading)) return;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    for (std::size_t j = i + 1; j < boxes.size(); ++j) {
      if (!BoxesMayTouch(boxes[i], boxes[j])) continue;
      if (BoxesOverlap(AsOriented(boxes[i]), AsOriented(boxes[j]), overlap_tolerance_m)) {
        overlapping_.push_back(KeyOf(boxes[i], boxes[j]));
      }
    }
  }
  std::sort(overlapping_.begin(), overlapping_.end());
}

PairContact ContactRule::Between(const PartBox& a, const PartBox& b) const {
  if (!parts_collide_ || !BoxesMayTouch(a, b)) return PairContact::kNone;
  switch (reading_) {
    case PartContacts::kAllParts:
      return PairContact::kFull;
    case PartContacts::kNeighboursIgnored:
      return a.part + 1 == b.part || b.part + 1 == a.part ? PairContact::kNone : PairContact::kFull;
    case PartContacts::kOverlapsIgnored:
    case PartContacts::kOverlapsUnpushed:
      if (!std::binary_search(overlapping_.begin(), overlapping_.end(), KeyOf(a, b))) {
        return PairContact::kFull;
      }
      return reading_ == PartContacts::kOverlapsIgnored ? PairContact::kNone
                                                        : PairContact::kUnpushed;
    case PartContacts::kGroundOnly:
      return PairContact::kNone;
  }
  return PairContact::kNone;
}

}  // namespace ribo
