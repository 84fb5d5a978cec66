// The in-process evaluator: evaluates a generation's jobs in the calling thread, for tests,
// benchmarks and problems cheap enough not to need workers.
#pragma once

#include <functional>

#include "common/cppn/genome.h"
#include "common/util/result.h"
#include "master/neat/neat.h"

namespace ribo {

// The fitness of a genome, or why it could not be evaluated.
using FitnessFunction = std::function<Result<double>(const Genome&)>;

// Evaluates every pending job of the current generation in job order, reports the results and
// advances the run. Fails, leaving the generation open, on the first failed evaluation or
// refused report.
Result<GenerationStats> EvaluateGeneration(Neat& run, const FitnessFunction& fitness);

// The same with all a search mode sees of a genome (Assessment), not only its fitness.
using AssessFunction = std::function<Result<Assessment>(const Genome&)>;
Result<GenerationStats> AssessGeneration(Neat& run, const AssessFunction& assess);

}  // namespace ribo
