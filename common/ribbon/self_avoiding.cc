// The self-avoiding printer: fold choices ranked by desire, placed segment by segment.
#include "common/ribbon/self_avoiding.h"

#include <algorithm>
#include <cmath>
#include <span>

#include "common/ribbon/box_overlap.h"
#include "common/ribbon/decode.h"
#include "common/ribbon/geometry.h"

namespace ribo {

std::array<Fold, 5> RankedFolds(double ud, double lr, double threshold) {
  if (!std::isfinite(ud)) ud = 0.0;
  if (!std::isfinite(lr)) lr = 0.0;
  // The tie order; a stable sort by desire keeps it among equals.
  std::array<std::pair<double, Fold>, 5> desire = {{{threshold, Fold::kNone},
                                                    {lr, Fold::kLeft},
                                                    {-lr, Fold::kRight},
                                                    {ud, Fold::kUp},
                                                    {-ud, Fold::kDown}}};
  std::stable_sort(desire.begin(), desire.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::array<Fold, 5> ranked{};
  for (std::size_t i = 0; i < ranked.size(); ++i) ranked[i] = desire[i].second;
  return ranked;
}

SelfAvoidingFolds FoldSelfAvoiding(const std::vector<std::array<Fold, 5>>& choices,
                                   std::uint32_t motor_spacing, const FoldingConfig& folding) {
  const std::uint32_t k = motor_spacing;
  const auto segments = static_cast<std::uint32_t>(choices.size());
  const std::array<Eigen::Matrix3d, 5> turn = FoldTurns(folding.fold_angle_deg);
  const double length = folding.segment_length_m;
  const Eigen::Vector3d half(length / 2, folding.segment_width_m / 2,
                             folding.segment_thickness_m / 2);
  // Boxes whose centres are this far apart cannot overlap.
  const double reach2 = 4.0 * half.squaredNorm();

  SelfAvoidingFolds out;
  out.pattern.assign(segments, Fold::kNone);
  std::vector<OrientedBox> placed;
  placed.reserve(segments);
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  const auto fits = [&](std::uint32_t p, const OrientedBox& box) {
    const std::uint32_t part = p / k;
    if (part < 2) return true;
    for (std::uint32_t s = 0; s < (part - 1) * k; ++s) {  // Parts at least two before.
      if ((placed[s].center - box.center).squaredNorm() >= reach2) continue;
      if (BoxesOverlap(placed[s], box, folding.overlap_tolerance_m)) return false;
    }
    return true;
  };
  for (std::uint32_t p = 0; p < segments; ++p) {
    const bool foldable = p > 0 && p % k != 0;
    const std::size_t options = out.stuck ? 1 : (foldable ? choices[p].size() : 1);
    bool taken = false;
    for (std::size_t c = 0; c < options; ++c) {
      const Fold fold = foldable ? choices[p][c] : Fold::kNone;
      const Eigen::Matrix3d next =
          fold == Fold::kNone ? frame : frame * turn[static_cast<int>(fold)];
      const OrientedBox box{start + next.col(0) * (length / 2), next, half};
      // Past a stuck position the design is as the CPPN asked; nothing more is checked.
      if (!out.stuck && !fits(p, box)) continue;
      if (c > 0) out.fallbacks.push_back({p, choices[p][0], fold});
      out.pattern[p] = fold;
      frame = next;
      placed.push_back(box);
      start += frame.col(0) * length;
      taken = true;
      break;
    }
    if (!taken) {
      // No choice fits: keep the most desired one, which the fold check will reject here.
      out.stuck = p;
      const Fold fold = foldable ? choices[p][0] : Fold::kNone;
      const Eigen::Matrix3d next =
          fold == Fold::kNone ? frame : frame * turn[static_cast<int>(fold)];
      out.pattern[p] = fold;
      frame = next;
      placed.push_back({start + frame.col(0) * (length / 2), frame, half});
      start += frame.col(0) * length;
    }
  }
  return out;
}

FoldPattern DesignFolds(Network& network, const RibbonLayout& layout, const FoldingConfig& folding,
                        std::vector<Fallback>* fallbacks) {
  if (layout.folding == FoldingMode::kAsDesigned || layout.collisions == CollisionMode::kOff) {
    return DecodeRibbon(network, layout, folding.fold_threshold, folding.output_sigmoid_slope);
  }
  std::array<double, kVariableLengthOutputs> out{};
  const std::span<double> outputs(out.data(), network.num_outputs());
  std::uint32_t segments = layout.segments;
  if (layout.variable) {
    const std::array<double, kRibbonInputs> origin{0.0, 0.0};
    network.Activate(origin, outputs, folding.output_sigmoid_slope);
    segments = LengthFromOutput(out[2], *layout.variable, layout.motor_spacing);
  }
  std::vector<std::array<Fold, 5>> choices(segments, std::array<Fold, 5>{});
  for (std::uint32_t p = 1; p < segments; ++p) {
    if (p % layout.motor_spacing == 0) continue;
    const CppnInputs in = InputsAt(p, segments);
    const std::array<double, kRibbonInputs> inputs{in.x, in.d};
    network.Activate(inputs, outputs, folding.output_sigmoid_slope);
    choices[p] = RankedFolds(out[0], out[1], folding.fold_threshold);
  }
  SelfAvoidingFolds folds = FoldSelfAvoiding(choices, layout.motor_spacing, folding);
  if (fallbacks) *fallbacks = std::move(folds.fallbacks);
  return folds.pattern;
}

}  // namespace ribo
