// Fold targets: a CPPN domain with a known optimum. A ribbon CPPN (the ribbon seed's inputs and
// outputs) is scored by how many positions of a fixed ribbon it folds as a target pattern does;
// the optimum folds every position right.
#pragma once

#include <cstdint>

#include "common/cppn/genome.h"
#include "common/ribbon/fold_pattern.h"
#include "common/ribbon/ribbon_config.h"
#include "common/util/result.h"
#include "master/domains/problem.h"

namespace ribo {

struct FoldTarget {
  FoldPattern pattern;
  RibbonLayout layout;          // Fixed length, pattern.size() segments.
  double fold_threshold = 0.4;  // As FoldingConfig's.
};

// The default target: the pattern a hand-made CPPN folds on 60 segments with a motor at 30,
// so an exact solution exists. It needs x (it is not symmetric) and a hidden node: up where
// sin(4x) is high, down where it is low, left near the centre.
FoldTarget DefaultFoldTarget();

// The hand-made CPPN of DefaultFoldTarget().
Genome FoldTargetReferenceGenome();

// Fitness: the share of foldable positions (not 0, not a motor boundary) folded as the target
// folds them; solved when all are. Fails when the genome does not compile or lacks the ribbon
// CPPN's inputs and outputs.
Result<Score> ScoreFoldTarget(const Genome& genome, const FoldTarget& target);

// The fixed-length ribbon seed (weights 0) and ScoreFoldTarget against `target`.
Problem FoldTargetProblem(const FoldTarget& target);

}  // namespace ribo
