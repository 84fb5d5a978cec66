// Validation of ribbon layouts and folding settings.
#include "common/ribbon/ribbon_config.h"

#include <cmath>

namespace ribo {
namespace {

std::string AboveLimit(const std::string& field, std::uint32_t segments) {
  return field + " " + std::to_string(segments) + " exceeds the limit of " +
         std::to_string(kMaxSegments) + " segments";
}

}  // namespace

Status ValidateLayout(const RibbonLayout& layout) {
  const std::uint32_t k = layout.motor_spacing;
  if (k == 0) return Error{"ribbon.motor_spacing must be at least 1"};
  if (layout.variable) {
    const LengthRange& range = *layout.variable;
    if (range.max_segments > kMaxSegments) {
      return Error{AboveLimit("ribbon.variable.max_segments", range.max_segments)};
    }
    if (range.min_segments > range.max_segments) {
      return Error{"ribbon.variable: min_segments " + std::to_string(range.min_segments) +
                   " exceeds max_segments " + std::to_string(range.max_segments)};
    }
    const std::uint32_t lowest = (range.min_segments + k - 1) / k * k;
    if (lowest == 0 || lowest > range.max_segments) {
      return Error{"ribbon.variable: no positive multiple of motor_spacing " + std::to_string(k) +
                   " lies in [" + std::to_string(range.min_segments) + ", " +
                   std::to_string(range.max_segments) + "]"};
    }
    return Status::Ok();
  }
  if (layout.segments > kMaxSegments) return Error{AboveLimit("ribbon.segments", layout.segments)};
  if (layout.segments == 0 || layout.segments % k != 0) {
    return Error{"ribbon.segments " + std::to_string(layout.segments) +
                 " must be a positive multiple of motor_spacing " + std::to_string(k)};
  }
  return Status::Ok();
}

Status ValidateFolding(const FoldingConfig& folding) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(folding.segment_length_m)) return Error{"segment_length_m must be > 0"};
  if (!positive(folding.segment_width_m)) return Error{"segment_width_m must be > 0"};
  if (!positive(folding.segment_thickness_m)) return Error{"segment_thickness_m must be > 0"};
  if (!positive(folding.fold_angle_deg) || folding.fold_angle_deg >= 180.0) {
    return Error{"fold_angle_deg must be in (0, 180)"};
  }
  if (!(folding.fold_threshold >= 0.0 && folding.fold_threshold < 1.0)) {
    return Error{"fold_threshold must be in [0, 1)"};
  }
  if (!(std::isfinite(folding.overlap_tolerance_m) && folding.overlap_tolerance_m >= 0.0)) {
    return Error{"overlap_tolerance_m must be >= 0"};
  }
  if (!positive(folding.output_sigmoid_slope)) return Error{"output_sigmoid_slope must be > 0"};
  return Status::Ok();
}

}  // namespace ribo
