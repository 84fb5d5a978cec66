// Assessments: the fold pattern refolded for its shape, the overlap share of rejected designs.
#include "master/sweep/assess_outcome.h"

#include "common/ribbon/fold_collision.h"
#include "common/ribbon/fold_pattern.h"
#include "common/ribbon/geometry.h"
#include "common/ribbon/morphology.h"

namespace ribo {

namespace pb = ::ribo::v1;

Assessment AssessOutcome(const JobOutcome& outcome, const RibbonLayout& layout,
                         const FoldingConfig& folding, const NeatConfig& neat) {
  Assessment assessment{outcome.fitness, outcome.fitness, {}, {}};
  assessment.barred_from_grid = neat.search == SearchMode::kMapElites &&
                                !neat.map_elites.admit_rejected && outcome.status != pb::OK;
  const bool graded = neat.graded_rejection && outcome.status == pb::FOLD_COLLISION;
  if (neat.search == SearchMode::kObjective && !graded) return assessment;

  // An outcome without a usable pattern (an invalid job) has no shape: all zeros.
  Result<FoldPattern> pattern = ParseFoldPattern(outcome.fold_pattern, layout.motor_spacing);
  if (!pattern || pattern->empty()) {
    if (neat.search == SearchMode::kNovelty) assessment.behaviour.assign(kBehaviourSize, 0.0);
    return assessment;
  }
  const FoldedRibbon ribbon = FoldRibbon(*pattern, layout.motor_spacing, folding);
  if (graded) assessment.objective = -OverlappingPartShare(ribbon, folding.overlap_tolerance_m);
  const Morphology shape = MorphologyOf(*pattern, ribbon);
  if (neat.search == SearchMode::kNovelty) {
    assessment.behaviour = {shape.end_point.x(),     shape.end_point.y(),    shape.end_point.z(),
                            shape.extents.x(),       shape.extents.y(),      shape.extents.z(),
                            outcome.displacement[0], outcome.displacement[1]};
  }
  if (neat.search == SearchMode::kMapElites)
    assessment.niche = {shape.height_ratio, shape.fold_share};
  return assessment;
}

}  // namespace ribo
