// The configuration of a ribbon (its length, motors, collision rule) and of the folding printer.
// Defaults are those of docs/model.md; the schema (proto/ribo/v1/ribo.proto) carries the same.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "common/util/result.h"

namespace ribo {

enum class CollisionMode : std::uint8_t {
  kOn,   // Fold check before simulation; parts collide with each other and the ground.
  kOff,  // No fold check; parts pass through each other; only ground contacts.
};

enum class FoldingMode : std::uint8_t {
  kAsDesigned,    // Every fold as the CPPN asks (the paper).
  kSelfAvoiding,  // A fold that would collide gives way to the next most desired one.
};

// How a left or right fold turns the ribbon (docs/model.md "Geometry"). Up and down turn about
// the width axis l in both.
enum class FoldGeometry : std::uint8_t {
  kPerpendicular,   // Left and right turn about the normal n: the ribbon bends in its plane.
  kDiagonalCrease,  // Left and right crease along an in-plane diagonal, (f + l) or (f - l).
};

// What the CPPN's bias node carries (docs/model.md "CPPN").
enum class BiasInput : std::uint8_t {
  kConstant,     // 1, NEAT's bias.
  kAbsPosition,  // |x|, as the authors' simulator feeds its node labelled bias.
};

// The longest ribbon a layout may ask for. An input sanity limit, not a model number: 33 times
// the paper's longest ribbon (300 segments), so that a mistyped length is an error instead of
// an allocation that fails or a decode that never ends.
inline constexpr std::uint32_t kMaxSegments = 10000;

struct LengthRange {
  std::uint32_t min_segments = 60;
  std::uint32_t max_segments = 300;

  bool operator==(const LengthRange&) const = default;
};

struct RibbonLayout {
  std::uint32_t segments = 60;          // Fixed length; ignored when `variable` is set.
  std::optional<LengthRange> variable;  // The CPPN chooses the length in this range.
  std::uint32_t motor_spacing = 30;     // k: a hinge motor every k segments.
  CollisionMode collisions = CollisionMode::kOn;
  FoldingMode folding = FoldingMode::kAsDesigned;  // Self-avoiding only with collisions on.

  bool operator==(const RibbonLayout&) const = default;
};

// The printer and the material: how big a segment is and how the CPPN's outputs become folds.
struct FoldingConfig {
  double segment_length_m = 0.5;     // Along the feed direction.
  double segment_width_m = 0.4;      // Across the ribbon, in its plane.
  double segment_thickness_m = 0.1;  // Normal to the ribbon's plane.
  double fold_angle_deg = 45.0;
  double fold_threshold = 0.4;         // An output folds only when its magnitude exceeds this.
  double overlap_tolerance_m = 0.001;  // Boxes that only touch (or overlap less) don't collide.
  double output_sigmoid_slope = 4.9;   // s of the outputs' bipolar sigmoid 2/(1+e^(-s x)) - 1.
  FoldGeometry geometry = FoldGeometry::kPerpendicular;
  BiasInput bias_input = BiasInput::kConstant;

  bool operator==(const FoldingConfig&) const = default;
};

// Checks the layout alone: a positive spacing, a fixed length that is a positive multiple of
// it, a variable range that holds one, and no length above kMaxSegments. Returns the problem,
// or nothing when valid.
Status ValidateLayout(const RibbonLayout& layout);
// Checks that lengths and the output slope are positive, the angle in (0, 180) and the
// threshold in [0, 1).
Status ValidateFolding(const FoldingConfig& folding);

// Number of motors of a ribbon of `segments` segments: hinges at k, 2k, ..., N - k.
inline std::uint32_t MotorCount(std::uint32_t segments, std::uint32_t motor_spacing) {
  return segments / motor_spacing - 1;
}

}  // namespace ribo
