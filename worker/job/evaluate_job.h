// EvaluateJob: the worker's seam between the schema and the simulation core. A job message
// becomes an EvaluationRequest (checked once here), is evaluated, and comes back as a result
// message that names the job.
#pragma once

#include <optional>

#include "common/ribbon/geometry.h"
#include "common/util/result.h"
#include "ribo/v1/ribo.pb.h"
#include "worker/sim/evaluate.h"

namespace ribo {

// Everything a job asks for, or why it cannot be evaluated.
Result<EvaluationRequest> RequestFromJob(const ::ribo::v1::EvaluationJob& job);

// A job's robot folded, before the fold check and the simulation.
struct FoldedJob {
  EvaluationRequest request;
  FoldPattern pattern;
  FoldedRibbon ribbon;
  std::vector<Fallback> fallbacks;  // Of self-avoiding folding.
};
Result<FoldedJob> FoldJob(const ::ribo::v1::EvaluationJob& job);

// The result message for `evaluation` of `job`: the job's identity copied, every outcome field.
::ribo::v1::EvaluationResult ResultToProto(const Evaluation& evaluation,
                                           const ::ribo::v1::EvaluationJob& job,
                                           double compute_time_s);

// Evaluates a job; invalid jobs give INVALID_INPUT results, never exceptions. Measures its own
// wall time into compute_time_s, the one field that differs between identical runs. `steps`, if
// given, watches the simulation without changing the result.
::ribo::v1::EvaluationResult EvaluateJob(const ::ribo::v1::EvaluationJob& job,
                                         StepObserver* steps = nullptr);

// The same, for a simulation that `phases` may stop (the worker's, when it is told to stop):
// nothing when it did; else the result EvaluateJob gives, but for compute_time_s.
std::optional<::ribo::v1::EvaluationResult> EvaluateJobUnlessStopped(
    const ::ribo::v1::EvaluationJob& job, PhaseObserver& phases);

}  // namespace ribo
