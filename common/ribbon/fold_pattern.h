// FoldPattern: the fold at every position of a ribbon, and its text form (". U D L R").
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/util/result.h"
#include "common/util/rng.h"

namespace ribo {

enum class Fold : std::uint8_t { kNone, kUp, kDown, kLeft, kRight };

// Entry p is the fold between segment p - 1 and segment p, so entry 0 is always kNone and
// entries at motor boundaries (multiples of the spacing) are kNone too.
using FoldPattern = std::vector<Fold>;

char FoldChar(Fold fold);
std::string FormatFoldPattern(const FoldPattern& pattern);

// Parses one character per segment. Fails, naming the position, on an unknown character, a
// fold at position 0 or at a motor boundary, or a length that is not a positive multiple of
// `motor_spacing`.
Result<FoldPattern> ParseFoldPattern(std::string_view text, std::uint32_t motor_spacing);

// The same pattern with left and right exchanged: the mirror image through the ribbon's plane
// of symmetry (the f-n plane of the first segment).
FoldPattern MirrorLeftRight(const FoldPattern& pattern);

// A random legal pattern for benchmarks and tests: each position that may fold (not 0, not a
// motor boundary) folds with probability `fold_chance`, in one of the four directions.
FoldPattern RandomFoldPattern(Rng& rng, std::uint32_t segments, std::uint32_t motor_spacing,
                              double fold_chance);

}  // namespace ribo
