// The XOR problem, NEAT's classic test: two inputs, a bias and one sigmoid output must compute
// exclusive or, which needs at least one hidden node.
#pragma once

#include "common/cppn/genome.h"
#include "common/util/result.h"
#include "master/domains/problem.h"

namespace ribo {

// Nodes 0, 1 inputs, 2 bias, 3 the sigmoid output; links 0 -> 3, 1 -> 3, 2 -> 3 with
// innovation numbers 0, 1, 2 and weight 0.
Genome XorSeedGenome();

// Fitness (4 - sum of absolute errors)^2, in [0, 16]; solved when every case is on the right
// side of 0.5. Fails when the genome does not compile or does not have 2 inputs and 1 output.
Result<Score> ScoreXor(const Genome& genome);

// The seed and ScoreXor.
Problem XorProblem();

}  // namespace ribo
