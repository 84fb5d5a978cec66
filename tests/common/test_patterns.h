// Fold patterns shared by the tests: built position by position, so each test says which folds.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <string>
#include <utility>

namespace ribo::testing {

// `segments` straight segments, with `fold` at each of `positions`.
inline std::string PatternWith(std::uint32_t segments,
                               std::initializer_list<std::pair<std::uint32_t, char>> folds) {
  std::string text(segments, '.');
  for (const auto& [position, fold] : folds) text[position] = fold;
  return text;
}

// 60 segments that turn back (four left folds at 11-14) and then cross the first segments
// (two more at 21, 22): segment 23 overlaps segment 2. With motors every 10 segments that is
// parts 0 and 2 (a fold collision); every 20 it is parts 0 and 1 (allowed).
inline std::string CrossingPattern() {
  return PatternWith(60, {{11, 'L'}, {12, 'L'}, {13, 'L'}, {14, 'L'}, {21, 'L'}, {22, 'L'}});
}

}  // namespace ribo::testing
