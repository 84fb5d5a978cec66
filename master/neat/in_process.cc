// Sequential evaluation of a generation.
#include "master/neat/in_process.h"

#include <string>

namespace ribo {

Result<GenerationStats> EvaluateGeneration(Neat& run, const FitnessFunction& fitness) {
  for (const Job& job : run.PendingJobs()) {
    const Result<double> value = fitness(*job.genome);
    if (!value) return Error{"genome " + std::to_string(job.genome->id) + ": " + value.error()};
    const Result<ReportOutcome> outcome = run.Report(job.key, *value);
    if (!outcome) return Error{outcome.error()};
  }
  return run.Advance();
}

}  // namespace ribo
