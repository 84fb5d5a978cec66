// Job message -> evaluation -> result message.
#include "worker/evaluate_job.h"

#include <chrono>

#include "common/proto/convert.h"

namespace ribo {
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
  }
  return pb::EVALUATION_STATUS_UNSPECIFIED;
}

}  // namespace

Result<PhysicsConfig> PhysicsFromProto(const pb::SimulationSpec& m) {
  PhysicsConfig c;
  c.density_kg_per_m3 = m.density_kg_per_m3();
  c.amplitude_rad = m.amplitude_rad();
  c.angular_frequency_rad_per_step = m.angular_frequency_rad_per_step();
  c.phase_offset_rad = m.phase_offset_rad();
  c.target_limit_deg = m.target_limit_deg();
  c.servo_gain_per_s = m.servo_gain_per_s();
  c.max_torque_n_m = m.max_torque_n_m();
  c.joint_stop_deg = m.joint_stop_deg();
  c.steps = m.steps();
  c.time_step_s = m.time_step_s();
  c.gravity_m_per_s2 = m.gravity_m_per_s2();
  c.erp = m.erp();
  c.cfm = m.cfm();
  c.friction_mu = m.friction_mu();
  c.drop_height_m = m.drop_height_m();
  c.instability_limit_m = m.instability_limit_m();
  c.quickstep_iterations = m.quickstep_iterations();
  c.max_contacts_per_pair = m.max_contacts_per_pair();
  c.ode_seed = m.ode_seed();
  switch (m.engine()) {
    case pb::FAST:
      c.engine = SimulationEngine::kFast;
      break;
    case pb::REFERENCE:
      c.engine = SimulationEngine::kReference;
      break;
    default:
      return Error{"simulation.engine must be FAST or REFERENCE"};
  }
  if (auto problem = ValidatePhysics(c)) return Error{"simulation." + *problem};
  return c;
}

void PhysicsToProto(const PhysicsConfig& c, pb::SimulationSpec* m) {
  m->set_density_kg_per_m3(c.density_kg_per_m3);
  m->set_amplitude_rad(c.amplitude_rad);
  m->set_angular_frequency_rad_per_step(c.angular_frequency_rad_per_step);
  m->set_phase_offset_rad(c.phase_offset_rad);
  m->set_target_limit_deg(c.target_limit_deg);
  m->set_servo_gain_per_s(c.servo_gain_per_s);
  m->set_max_torque_n_m(c.max_torque_n_m);
  m->set_joint_stop_deg(c.joint_stop_deg);
  m->set_steps(c.steps);
  m->set_time_step_s(c.time_step_s);
  m->set_gravity_m_per_s2(c.gravity_m_per_s2);
  m->set_erp(c.erp);
  m->set_cfm(c.cfm);
  m->set_friction_mu(c.friction_mu);
  m->set_drop_height_m(c.drop_height_m);
  m->set_instability_limit_m(c.instability_limit_m);
  m->set_quickstep_iterations(c.quickstep_iterations);
  m->set_max_contacts_per_pair(c.max_contacts_per_pair);
  m->set_ode_seed(c.ode_seed);
  m->set_engine(c.engine == SimulationEngine::kReference ? pb::REFERENCE : pb::FAST);
}

Result<EvaluationRequest> RequestFromJob(const pb::EvaluationJob& job) {
  EvaluationRequest request;
  Result<RibbonLayout> layout = LayoutFromProto(job.ribbon());
  if (!layout) return Error{layout.error()};
  request.layout = *layout;
  Result<FoldingConfig> folding = FoldingFromProto(job.simulation());
  if (!folding) return Error{folding.error()};
  request.folding = *folding;
  Result<PhysicsConfig> physics = PhysicsFromProto(job.simulation());
  if (!physics) return Error{physics.error()};
  request.physics = *physics;
  switch (job.robot_case()) {
    case pb::EvaluationJob::kGenome: {
      Result<Genome> genome = GenomeFromProto(job.genome());
      if (!genome)
        return Error{"genome " + std::to_string(job.genome().id()) + ": " + genome.error()};
      request.robot = std::move(genome).value();
      break;
    }
    case pb::EvaluationJob::kFoldPattern: {
      Result<FoldPattern> pattern =
          ParseFoldPattern(job.fold_pattern(), request.layout.motor_spacing);
      if (!pattern) return Error{pattern.error()};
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
  if (!request) return Error{request.error()};
  Result<FoldPattern> pattern = ResolveFoldPattern(*request);
  if (!pattern) return Error{pattern.error()};
  FoldedRibbon ribbon = FoldRibbon(*pattern, request->layout.motor_spacing, request->folding);
  return FoldedJob{std::move(request).value(), std::move(pattern).value(), std::move(ribbon)};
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

pb::EvaluationResult EvaluateJob(const pb::EvaluationJob& job, StepObserver* steps,
                                 PhaseObserver* phases) {
  const auto begin = std::chrono::steady_clock::now();
  Result<EvaluationRequest> request = RequestFromJob(job);
  Evaluation evaluation;
  if (request) {
    evaluation = Evaluate(*request, phases, steps);
  } else {
    evaluation.status = EvaluationStatus::kInvalidInput;
    evaluation.reason = request.error();
  }
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - begin;
  return ResultToProto(evaluation, job, elapsed.count());
}

}  // namespace ribo
