// Sequential evaluation of a generation.
#include "master/neat/in_process.h"

#include <string>

namespace ribo {

Result<GenerationStats> EvaluateGeneration(Neat& run, const FitnessFunction& fitness) {
  return AssessGeneration(run, [&](const Genome& genome) -> Result<Assessment> {
    const Result<double> value = fitness(genome);
    if (!value) return value.failure();
    return Assessment{*value, *value, {}, {}};
  });
}

Result<GenerationStats> AssessGeneration(Neat& run, const AssessFunction& assess) {
  for (const Job& job : run.PendingJobs()) {
    const Result<Assessment> value = assess(*job.genome);
    if (!value) return value.failure().Within("genome " + std::to_string(job.genome->id) + ": ");
    const Result<ReportOutcome> outcome = run.Report(job.key, *value);
    if (!outcome) return outcome.failure();
  }
  return run.Advance();
}

}  // namespace ribo
