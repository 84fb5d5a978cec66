// Job message -> evaluation -> result message.
#include "worker/job/evaluate_job.h"

#include <chrono>

#include "common/proto/convert.h"
#include "common/proto/unknown_fields.h"

namespace ribo {

namespace pb = ::ribo::v1;
namespace {

pb::EvaluationStatus StatusToProto(EvaluationStatus status) {
  switch (status) {
    case EvaluationStatus::kOk:
      return pb::OK;
    case EvaluationStatus::kFoldCollision:
      return pb::FOLD_COLLISION;
    case EvaluationStatus::kUnstable:
      return pb::UNSTABLE;
    case EvaluationStatus::kInvalidInput:
      return pb::INVALID_INPUT;
    case EvaluationStatus::kAbandoned:  // Never sent: EvaluateJobUnlessStopped returns nothing.
      break;
  }
  return pb::EVALUATION_STATUS_UNSPECIFIED;
}

// An evaluation of a job, and the wall time it took.
struct TimedEvaluation {
  Evaluation evaluation;
  double seconds = 0.0;
};

TimedEvaluation EvaluateTimed(const pb::EvaluationJob& job, PhaseObserver* phases,
                              StepObserver* steps) {
  const auto begin = std::chrono::steady_clock::now();
  Result<EvaluationRequest> request = RequestFromJob(job);
  TimedEvaluation timed;
  if (request) {
    timed.evaluation = Evaluate(*request, phases, steps);
  } else {
    timed.evaluation.status = EvaluationStatus::kInvalidInput;
    timed.evaluation.reason = request.error();
  }
  timed.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return timed;
}

}  // namespace

Result<EvaluationRequest> RequestFromJob(const pb::EvaluationJob& job) {
  // A field this build does not know means a job of another model (docs/reliability.md).
  if (const std::optional<std::string> unknown = FirstUnknownField(job)) {
    return Error{"the job carries " + *unknown + ", which this worker (model version " +
                 std::to_string(pb::MODEL_VERSION_CURRENT) +
                 ") does not know: a job of another model"};
  }
  EvaluationRequest request;
  Result<RibbonLayout> layout = LayoutFromProto(job.ribbon());
  if (!layout) return layout.failure();
  request.layout = *layout;
  Result<FoldingConfig> folding = FoldingFromProto(job.simulation());
  if (!folding) return folding.failure();
  request.folding = *folding;
  Result<PhysicsConfig> physics = PhysicsFromProto(job.simulation());
  if (!physics) return physics.failure();
  request.physics = *physics;
  switch (job.robot_case()) {
    case pb::EvaluationJob::kGenome: {
      Result<Genome> genome = GenomeFromProto(job.genome());
      if (!genome)
        return genome.failure().Within("genome " + std::to_string(job.genome().id()) + ": ");
      request.robot = std::move(genome).value();
      break;
    }
    case pb::EvaluationJob::kFoldPattern: {
      Result<FoldPattern> pattern =
          ParseFoldPattern(job.fold_pattern(), request.layout.motor_spacing);
      if (!pattern) return pattern.failure();
      request.robot = std::move(pattern).value();
      break;
    }
    case pb::EvaluationJob::ROBOT_NOT_SET:
      return Error{"the job has neither a genome nor a fold pattern"};
  }
  return request;
}

Result<FoldedJob> FoldJob(const pb::EvaluationJob& job) {
  Result<EvaluationRequest> request = RequestFromJob(job);
  if (!request) return request.failure();
  std::vector<Fallback> fallbacks;
  Result<ResolvedRobot> robot = ResolveRobot(*request, &fallbacks);
  if (!robot) return robot.failure();
  FoldedRibbon ribbon = FoldRibbon(robot->pattern, request->layout.motor_spacing, request->folding);
  return FoldedJob{std::move(request).value(), std::move(robot->pattern), std::move(ribbon),
                   std::move(fallbacks)};
}

pb::EvaluationResult ResultToProto(const Evaluation& e, const pb::EvaluationJob& job,
                                   double compute_time_s) {
  pb::EvaluationResult result;
  result.set_sweep_id(job.sweep_id());
  result.set_epoch(job.epoch());
  if (job.has_key()) *result.mutable_key() = job.key();
  result.set_attempt(job.attempt());
  result.set_status(StatusToProto(e.status));
  if (!e.reason.empty()) result.set_reason(e.reason);
  result.set_fitness(e.fitness);
  result.set_segments(e.segments);
  result.set_motors(e.motors);
  result.set_fold_pattern(FormatFoldPattern(e.pattern));
  *result.mutable_start_center_of_mass() = Vec3ToProto(e.start_com);
  *result.mutable_end_center_of_mass() = Vec3ToProto(e.end_com);
  result.set_steps_simulated(e.steps_simulated);
  result.set_compute_time_s(compute_time_s);
  if (e.collision) {
    *result.mutable_fold_collision() =
        SegmentPairToProto(*e.collision, job.ribbon().motor_spacing());
  }
  return result;
}

pb::EvaluationResult EvaluateJob(const pb::EvaluationJob& job, StepObserver* steps) {
  const TimedEvaluation timed = EvaluateTimed(job, nullptr, steps);
  return ResultToProto(timed.evaluation, job, timed.seconds);
}

std::optional<pb::EvaluationResult> EvaluateJobUnlessStopped(const pb::EvaluationJob& job,
                                                             PhaseObserver& phases) {
  const TimedEvaluation timed = EvaluateTimed(job, &phases, nullptr);
  if (timed.evaluation.status == EvaluationStatus::kAbandoned) return std::nullopt;
  return ResultToProto(timed.evaluation, job, timed.seconds);
}

}  // namespace ribo
