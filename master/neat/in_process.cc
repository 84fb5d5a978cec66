// Sequential evaluation of a generation.
#include "master/neat/in_process.h"

#include <string>

namespace ribo {

Result<GenerationStats> EvaluateGeneration(Neat& run, const FitnessFunction& fitness) {
  for (const Job& job : run.PendingJobs()) {
    const Result<double> value = fitness(*job.genome);
    if (!value) return value.failure().Within("genome " + std::to_string(job.genome->id) + ": ");
    const Result<ReportOutcome> outcome = run.Report(job.key, *value);
    if (!outcome) return outcome.failure();
  }
  return run.Advance();
}

}  // namespace ribo
