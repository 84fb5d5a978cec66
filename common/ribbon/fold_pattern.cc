// Text form of fold patterns.
#include "common/ribbon/fold_pattern.h"

namespace ribo {

char FoldChar(Fold fold) {
  switch (fold) {
    case Fold::kNone:
      return '.';
    case Fold::kUp:
      return 'U';
    case Fold::kDown:
      return 'D';
    case Fold::kLeft:
      return 'L';
    case Fold::kRight:
      return 'R';
  }
  return '?';
}

std::string FormatFoldPattern(const FoldPattern& pattern) {
  std::string text;
  text.reserve(pattern.size());
  for (Fold fold : pattern) text.push_back(FoldChar(fold));
  return text;
}

Result<FoldPattern> ParseFoldPattern(std::string_view text, std::uint32_t motor_spacing) {
  if (motor_spacing == 0) return Error{"fold pattern: motor spacing must be at least 1"};
  if (text.empty() || text.size() % motor_spacing != 0) {
    return Error{"fold pattern has " + std::to_string(text.size()) +
                 " segments, not a positive multiple of the motor spacing " +
                 std::to_string(motor_spacing)};
  }
  FoldPattern pattern(text.size(), Fold::kNone);
  for (std::size_t p = 0; p < text.size(); ++p) {
    const char c = text[p];
    Fold fold;
    switch (c) {
      case '.':
        fold = Fold::kNone;
        break;
      case 'U':
        fold = Fold::kUp;
        break;
      case 'D':
        fold = Fold::kDown;
        break;
      case 'L':
        fold = Fold::kLeft;
        break;
      case 'R':
        fold = Fold::kRight;
        break;
      default:
        return Error{"fold pattern position " + std::to_string(p) + ": '" + std::string(1, c) +
                     "' is not one of . U D L R"};
    }
    if (fold != Fold::kNone && p == 0) {
      return Error{"fold pattern position 0: '" + std::string(1, c) +
                   "' but the first segment has nothing to fold against; use '.'"};
    }
    if (fold != Fold::kNone && p % motor_spacing == 0) {
      return Error{"fold pattern position " + std::to_string(p) + ": '" + std::string(1, c) +
                   "' at a motor boundary (every " + std::to_string(motor_spacing) +
                   " segments); control elements are never bent"};
    }
    pattern[p] = fold;
  }
  return pattern;
}

FoldPattern MirrorLeftRight(const FoldPattern& pattern) {
  FoldPattern mirrored = pattern;
  for (Fold& fold : mirrored) {
    if (fold == Fold::kLeft) {
      fold = Fold::kRight;
    } else if (fold == Fold::kRight) {
      fold = Fold::kLeft;
    }
  }
  return mirrored;
}

FoldPattern RandomFoldPattern(Rng& rng, std::uint32_t segments, std::uint32_t motor_spacing,
                              double fold_chance) {
  FoldPattern pattern(segments, Fold::kNone);
  for (std::uint32_t p = 1; p < segments; ++p) {
    if (p % motor_spacing != 0 && rng.Chance(fold_chance))
      pattern[p] = static_cast<Fold>(1 + rng.Below(4));
  }
  return pattern;
}

}  // namespace ribo
