// Self-avoiding folding, the paper's future work (section 6): "it will be determined during
// construction if a fold requested by the CPPN would result in a collision. In this event, the
// algorithm will choose the next most desired fold." docs/model.md "Self-avoiding folding".
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "common/cppn/network.h"
#include "common/ribbon/fold_pattern.h"
#include "common/ribbon/ribbon_config.h"

namespace ribo {

// The five choices at a position, most desired first: desire +ud for up, -ud for down, +lr for
// left, -lr for right and the threshold for no fold; ties go to no fold, then left, right, up,
// down. The first is FoldFromOutputs(ud, lr, threshold). A non-finite output counts as 0.
std::array<Fold, 5> RankedFolds(double ud, double lr, double threshold);

// Where the printer did not take the most desired fold.
struct Fallback {
  std::uint32_t position = 0;
  Fold wanted = Fold::kNone;
  Fold taken = Fold::kNone;
  bool operator==(const Fallback&) const = default;
};

struct SelfAvoidingFolds {
  FoldPattern pattern;
  std::vector<Fallback> fallbacks;
  // The first position where no choice fits, if any; from there on the pattern is as designed,
  // so the fold check rejects the design there, as for any collision.
  std::optional<std::uint32_t> stuck;
};

// Places segment after segment; at each position tries the choices in order (`choices[p]`; only
// no fold at position 0 and at motor boundaries) and takes the first whose new segment overlaps
// no segment of a part two or more parts before its own (the fold check's rule). REQUIRES:
// choices.size() is a positive multiple of motor_spacing.
SelfAvoidingFolds FoldSelfAvoiding(const std::vector<std::array<Fold, 5>>& choices,
                                   std::uint32_t motor_spacing, const FoldingConfig& folding);

// The fold pattern a ribbon CPPN designs, by the layout's folding mode: DecodeRibbon's for
// AS_DESIGNED (or with collisions off), FoldSelfAvoiding's over RankedFolds for SELF_AVOIDING.
// REQUIRES: CheckRibbonNetwork(network, layout).
FoldPattern DesignFolds(Network& network, const RibbonLayout& layout, const FoldingConfig& folding,
                        std::vector<Fallback>* fallbacks = nullptr);

}  // namespace ribo
