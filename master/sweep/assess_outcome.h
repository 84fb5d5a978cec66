// AssessOutcome: what NEAT's selection sees of a robot's outcome beyond its fitness, under the
// treatment's search (docs/model.md "Search beyond the paper"): the graded score of a rejected
// design, the behaviour novelty search compares, and the niche MAP-Elites files it under. Its
// shape comes from the fold pattern the outcome names, folded here as the printer folds it.
// Pure.
#pragma once

#include "common/ribbon/ribbon_config.h"
#include "master/neat/neat_config.h"
#include "master/neat/run_state.h"
#include "master/sweep/run_driver.h"

namespace ribo {

// The behaviour's values: the ribbon's far end from its start (3), the extents of its bounding
// box (3), the centre of mass's horizontal displacement over the walk (2). m.
inline constexpr std::size_t kBehaviourSize = 8;

// The paper's search (no grading) looks at the fitness alone, and nothing is folded.
Assessment AssessOutcome(const JobOutcome& outcome, const RibbonLayout& layout,
                         const FoldingConfig& folding, const NeatConfig& neat);

}  // namespace ribo
