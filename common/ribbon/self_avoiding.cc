// The self-avoiding printer: fold choices ranked by desire, placed segment by segment.
#include "common/ribbon/self_avoiding.h"

#include <algorithm>
#include <cmath>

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
  const std::array<Eigen::Matrix3d, 5> turn = FoldTurns(folding.fold_angle_deg, folding.geometry);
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
    // Position 0 and the motor boundaries have one choice; past a stuck position the design is
    // as the CPPN asked and nothing more is checked.
    const bool foldable = p > 0 && p % k != 0;
    const std::size_t options = foldable && !out.stuck ? choices[p].size() : 1;
    const auto box_for = [&](Fold fold) {
      const Eigen::Matrix3d next =
          fold == Fold::kNone ? frame : frame * turn[static_cast<int>(fold)];
      return OrientedBox{start + next.col(0) * (length / 2), next, half};
    };
    std::size_t chosen = 0;
    while (!out.stuck && chosen < options &&
           !fits(p, box_for(foldable ? choices[p][chosen] : Fold::kNone))) {
      ++chosen;
    }
    if (chosen == options) {
      out.stuck = p;  // No choice fits: the most desired, which the fold check rejects here.
      chosen = 0;
    } else if (chosen > 0) {
      out.fallbacks.push_back({p, choices[p][0], choices[p][chosen]});
    }
    const Fold fold = foldable ? choices[p][chosen] : Fold::kNone;
    const OrientedBox box = box_for(fold);
    out.pattern[p] = fold;
    frame = box.axes;
    placed.push_back(box);
    start += frame.col(0) * length;
  }
  return out;
}

FoldPattern DesignFolds(Network& network, const RibbonLayout& layout, const FoldingConfig& folding,
                        std::vector<Fallback>* fallbacks) {
  if (layout.folding == FoldingMode::kAsDesigned || layout.collisions == CollisionMode::kOff) {
    return DecodeRibbon(network, layout, folding.fold_threshold, ReadingOf(folding));
  }
  const std::uint32_t segments = QueryRibbonLength(network, layout, ReadingOf(folding));
  std::vector<std::array<Fold, 5>> choices(segments, std::array<Fold, 5>{});
  QueryRibbonFolds(network, layout, segments, ReadingOf(folding),
                   [&](std::uint32_t p, double ud, double lr) {
                     choices[p] = RankedFolds(ud, lr, folding.fold_threshold);
                   });
  SelfAvoidingFolds folds = FoldSelfAvoiding(choices, layout.motor_spacing, folding);
  if (fallbacks) *fallbacks = std::move(folds.fallbacks);
  return folds.pattern;
}

}  // namespace ribo
