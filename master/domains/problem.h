// Problem: a task with a known solution that NEAT is tested on, as a seed genome and a score.
#pragma once

#include <functional>

#include "common/cppn/genome.h"
#include "common/util/result.h"

namespace ribo {

struct Score {
  double fitness = 0.0;
  bool solved = false;  // The genome is a solution.

  bool operator==(const Score&) const = default;
};

struct Problem {
  Genome seed;  // Where evolution starts.
  std::function<Result<Score>(const Genome&)> score;
};

}  // namespace ribo
