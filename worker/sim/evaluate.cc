// One evaluation, from genome or pattern to fitness.
#include "worker/sim/evaluate.h"

#include "common/cppn/network.h"
#include "common/ribbon/decode.h"
#include "common/ribbon/geometry.h"
#include "common/ribbon/self_avoiding.h"

namespace ribo {
namespace {

Evaluation Invalid(std::string reason) {
  Evaluation e;
  e.status = EvaluationStatus::kInvalidInput;
  e.reason = std::move(reason);
  return e;
}

// The robot under physics.solver_seeds solver seeds from physics.ode_seed on (docs/model.md
// "Simulation", robust fitness): the fitness is their mean; the first seed gives the path and
// the steps; unstable or abandoned under any seed is that outcome, fitness 0. The step observer
// sees the first seed's simulation only; the phase observer sees every seed's, so it can stop any.
SimulationOutcome SimulateOverSeeds(const FoldedRibbon& ribbon, const PartContactModel& contacts,
                                    const PhysicsConfig& physics,
                                    std::span<const MotorDrive> drives, PhaseObserver* observer,
                                    StepObserver* steps) {
  SimulationOutcome first = Simulate(ribbon, contacts, physics, drives, observer, steps);
  if (physics.solver_seeds == 1 || first.status != SimulationStatus::kOk) return first;
  double sum = first.fitness;
  PhysicsConfig reseeded = physics;
  for (std::uint32_t s = 1; s < physics.solver_seeds; ++s) {
    reseeded.ode_seed = physics.ode_seed + s;
    const SimulationOutcome other = Simulate(ribbon, contacts, reseeded, drives, observer);
    first.scenery_contacts += other.scenery_contacts;
    first.part_contacts += other.part_contacts;
    if (other.status != SimulationStatus::kOk) {
      first.status = other.status;
      first.ode_error = other.ode_error;
      first.fitness = 0.0;
      return first;
    }
    sum += other.fitness;
  }
  first.fitness = sum / physics.solver_seeds;
  return first;
}

}  // namespace

Status CheckPatternFits(const FoldPattern& pattern, const RibbonLayout& layout) {
  const auto n = static_cast<std::uint32_t>(pattern.size());
  if (layout.variable) {
    if (n < layout.variable->min_segments || n > layout.variable->max_segments) {
      return Error{"fold pattern has " + std::to_string(n) +
                   " segments, outside the ribbon's range [" +
                   std::to_string(layout.variable->min_segments) + ", " +
                   std::to_string(layout.variable->max_segments) + "]"};
    }
  } else if (n != layout.segments) {
    return Error{"fold pattern has " + std::to_string(n) + " segments but the ribbon has " +
                 std::to_string(layout.segments)};
  }
  if (n % layout.motor_spacing != 0) {
    return Error{"fold pattern has " + std::to_string(n) +
                 " segments, not a multiple of the motor spacing " +
                 std::to_string(layout.motor_spacing)};
  }
  for (std::uint32_t p = 0; p < n; p += layout.motor_spacing) {
    if (pattern[p] != Fold::kNone) {
      return Error{"fold pattern position " + std::to_string(p) + ": '" +
                   std::string(1, FoldChar(pattern[p])) + "' at a motor boundary"};
    }
  }
  return Status::Ok();
}

Result<ResolvedRobot> ResolveRobot(const EvaluationRequest& request,
                                   std::vector<Fallback>* fallbacks) {
  if (Status problem = ValidateLayout(request.layout); !problem) return problem.failure();
  if (Status problem = ValidateFolding(request.folding); !problem) return problem.failure();
  const Controller controller = request.physics.controller;
  if (const auto* genome = std::get_if<Genome>(&request.robot)) {
    Result<Network> network = Network::Compile(*genome);
    const std::string where = "genome " + std::to_string(genome->id) + ": ";
    if (!network) return network.failure().Within(where);
    if (Status problem = CheckRibbonNetwork(*network, request.layout, controller); !problem)
      return problem.failure().Within(where);
    ResolvedRobot robot;
    robot.pattern = DesignFolds(network.value(), request.layout, request.folding, fallbacks);
    const auto segments = static_cast<std::uint32_t>(robot.pattern.size());
    robot.drives = controller == Controller::kCppnPhase
                       ? QueryMotorDrives(network.value(), request.layout, segments,
                                          ReadingOf(request.folding))
                       : AntiphaseDrives(MotorCount(segments, request.layout.motor_spacing),
                                         request.physics.phase_offset_rad);
    return robot;
  }
  if (controller == Controller::kCppnPhase) {
    return Error{
        "the CPPN_PHASE controller reads each motor's drive from the CPPN: give a "
        "genome, not a fold pattern"};
  }
  const auto& pattern = std::get<FoldPattern>(request.robot);
  if (Status problem = CheckPatternFits(pattern, request.layout); !problem)
    return problem.failure();
  const auto segments = static_cast<std::uint32_t>(pattern.size());
  return ResolvedRobot{pattern, AntiphaseDrives(MotorCount(segments, request.layout.motor_spacing),
                                                request.physics.phase_offset_rad)};
}

Evaluation Evaluate(const EvaluationRequest& request, PhaseObserver* observer,
                    StepObserver* steps) {
  if (Status problem = ValidatePhysics(request.physics); !problem) return Invalid(problem.error());
  Result<ResolvedRobot> resolved = ResolveRobot(request);
  if (!resolved) return Invalid(resolved.error());
  FoldPattern pattern = std::move(resolved->pattern);

  Evaluation result;
  const std::uint32_t k = request.layout.motor_spacing;
  result.segments = static_cast<std::uint32_t>(pattern.size());
  result.motors = MotorCount(result.segments, k);
  const FoldedRibbon ribbon = FoldRibbon(pattern, k, request.folding);
  result.pattern = std::move(pattern);

  const PartContactModel contacts{request.layout.collisions, request.folding.overlap_tolerance_m};
  if (request.layout.collisions == CollisionMode::kOn) {
    result.collision = FindFoldCollision(ribbon, request.folding.overlap_tolerance_m);
    if (result.collision) {
      result.status = EvaluationStatus::kFoldCollision;
      result.reason = "segments " + std::to_string(result.collision->first) + " and " +
                      std::to_string(result.collision->second) + " overlap";
      if (steps) ShowStartPose(ribbon, contacts, request.physics, *steps);
      return result;
    }
  }

  const SimulationOutcome sim =
      SimulateOverSeeds(ribbon, contacts, request.physics, resolved->drives, observer, steps);
  switch (sim.status) {
    case SimulationStatus::kOk:
      result.status = EvaluationStatus::kOk;
      break;
    case SimulationStatus::kUnstable:
      result.status = EvaluationStatus::kUnstable;
      // ODE fails inside the step after the last one simulated (or while the robot is built).
      result.reason =
          sim.ode_error.empty()
              ? "unstable at step " + std::to_string(sim.steps_simulated)
              : "unstable after step " + std::to_string(sim.steps_simulated) + ": " + sim.ode_error;
      break;
    case SimulationStatus::kAbandoned:
      result.status = EvaluationStatus::kAbandoned;
      result.reason = "abandoned after step " + std::to_string(sim.steps_simulated);
      break;
  }
  result.fitness = sim.fitness;
  result.start_com = sim.start_com;
  result.end_com = sim.end_com;
  result.steps_simulated = sim.steps_simulated;
  result.scenery_contacts = sim.scenery_contacts;
  result.part_contacts = sim.part_contacts;
  return result;
}

}  // namespace ribo
