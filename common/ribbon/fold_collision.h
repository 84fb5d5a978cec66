// The folding collision rule (paper, section 4.1): a design is discarded when segments of two
// parts separated by more than one motor overlap.
#pragma once

#include <cstdint>
#include <optional>

#include "common/ribbon/geometry.h"

namespace ribo {

struct SegmentPair {
  std::uint32_t first = 0;   // The earlier segment.
  std::uint32_t second = 0;  // The later segment.

  bool operator==(const SegmentPair&) const = default;
};

// The first overlap the printer would make: the smallest `second` whose box overlaps an earlier
// segment of a part at least two parts before it, and of those the smallest `first`. Nothing
// when the design is legal. Overlaps within a part or between neighbouring parts are allowed.
std::optional<SegmentPair> FindFoldCollision(const FoldedRibbon& ribbon, double tolerance);

// How much a design breaks the rule: the share of the part pairs it checks (at least two parts
// apart) that have overlapping segments. 0 for a legal design, and when there is no such pair.
double OverlappingPartShare(const FoldedRibbon& ribbon, double tolerance);

// How many pairs of segments of different parts overlap in the folded pose, neighbouring parts
// included: the pairs that start inside each other in the simulation (docs/model.md
// "Collisions", part_contacts).
std::uint32_t OverlappingSegmentPairs(const FoldedRibbon& ribbon, double tolerance);

}  // namespace ribo
