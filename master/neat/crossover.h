// Crossover of two genomes aligned by their historical markings.
#pragma once

#include "common/cppn/genome.h"
#include "common/util/rng.h"

namespace ribo {

// The child of `fitter` and `other`. Connection genes are aligned by innovation number:
// matching genes take their weight from either parent with equal probability; disjoint and
// excess genes come from `fitter`, and so do the node genes, so the child has the fitter
// parent's structure (and stays acyclic). A gene disabled in a parent it is inherited from is
// enabled in the child with probability `reenable_probability`, else disabled. The child keeps
// fitter's id.
// REQUIRES: both parents' connections sorted by innovation number.
Genome Crossover(const Genome& fitter, const Genome& other, double reenable_probability, Rng& rng);

}  // namespace ribo
