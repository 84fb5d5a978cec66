// The step loop: the world configured, the robot built, then for each step the hinges driven,
// the contacts made and the world stepped, until the last step or an unstable robot.
#include "worker/sim/simulate.h"

#include <cstdint>
#include <vector>

#include "common/sim/hinge_drive.h"
#include "worker/sim/contacts.h"
#include "worker/sim/ode_robot.h"
#include "worker/sim/ode_scene.h"
#include "worker/sim/ode_terrain.h"

namespace ribo {
namespace {

// What one simulation is asked, fixed for its length (as MuJoCo's mjModel).
struct SimulationModel {
  const FoldedRibbon& ribbon;
  CollisionMode collisions;
  double overlap_tolerance_m;  // Which pairs overlap in the folded pose (contact_rule.h).
  const PhysicsConfig& physics;
  std::span<const MotorDrive> drives;
  std::uint32_t steps;  // 0: build and observe the start only.
};

// Who watches it; either may be null.
struct Watchers {
  PhaseObserver* phases = nullptr;
  StepObserver* steps = nullptr;
};

void ConfigureWorld(OdeScene& scene, const PhysicsConfig& physics) {
  dRandSetSeed(physics.ode_seed);  // QuickStep's constraint order draws from ODE's global RNG.
  dWorldSetGravity(scene.world(), 0, 0, physics.gravity_m_per_s2);
  dWorldSetERP(scene.world(), physics.erp);
  dWorldSetCFM(scene.world(), physics.cfm);
  dWorldSetQuickStepNumIterations(scene.world(), static_cast<int>(physics.quickstep_iterations));
}

// What it builds and changes as it steps (as MuJoCo's mjData): the ODE world, the terrain in it
// and the robot dropped to its start height. Members are built in this order and destroyed in
// the reverse one.
class SimulationData {
 public:
  explicit SimulationData(const SimulationModel& model)
      : scene_(/*with_space=*/model.physics.engine == SimulationEngine::kReference),
        terrain_(model.physics.terrain),
        ode_terrain_(scene_, terrain_) {
    ConfigureWorld(scene_, model.physics);
    BuildRobot(scene_, model.ribbon, model.physics, terrain_, robot_);
  }

  OdeScene& scene() { return scene_; }
  const OdeTerrain& terrain() const { return ode_terrain_; }
  const OdeRobot& robot() const { return robot_; }

 private:
  OdeScene scene_;
  Terrain terrain_;
  OdeTerrain ode_terrain_;
  OdeRobot robot_;
};

// Drives every hinge for `step` (hinge_drive.h).
void Actuate(const std::vector<dJointID>& hinges, std::span<const MotorDrive> drives,
             const PhysicsConfig& physics, std::uint32_t step) {
  for (std::uint32_t j = 0; j < hinges.size(); ++j) {
    const double velocity = HingeVelocity(physics, drives[j], step, dJointGetHingeAngle(hinges[j]));
    dJointSetHingeParam(hinges[j], dParamVel, velocity);
  }
}

// Whether `observer` (if any) lets the simulation enter `phase`.
bool MayEnter(PhaseObserver* observer, SimulationPhase phase) {
  return observer == nullptr || observer->Enter(phase) == PhaseVerdict::kGoOn;
}

// Steps the built scene model.steps times, filling `outcome` as it goes so that what was reached
// is known when ODE throws or the observer stops it.
void StepScene(const SimulationModel& model, SimulationData& data, const Watchers& watchers,
               SimulationOutcome& outcome) {
  const PhysicsConfig& physics = model.physics;
  const OdeRobot& robot = data.robot();
  const bool reference = physics.engine == SimulationEngine::kReference;
  OdeScene& scene = data.scene();
  const ContactRule rule(robot.boxes, model.collisions, physics.part_contacts,
                         model.overlap_tolerance_m);
  ContactMaker contacts(scene.world(), scene.contacts(), physics);
  SpaceContacts space(scene.space(), rule);
  BroadPhaseContacts broad(robot.boxes, robot.geoms, scene.ground(), data.terrain(), rule);
  outcome.start_com = CenterOfMass(robot);
  std::vector<BodyPose> poses;
  if (watchers.steps) {
    watchers.steps->Built(DescribeRobot(model.ribbon, robot));
    poses.resize(robot.bodies.size());
    ReadPoses(robot, poses);
    watchers.steps->Stepped(0, poses);
  }
  for (std::uint32_t step = 0; step < model.steps; ++step) {
    Actuate(robot.hinges, model.drives, physics, step);
    if (!MayEnter(watchers.phases, SimulationPhase::kCollide)) {
      outcome.status = SimulationStatus::kAbandoned;
      break;
    }
    if (reference) {
      space.Collide(contacts);
    } else {
      broad.Collide(contacts);
    }
    if (!MayEnter(watchers.phases, SimulationPhase::kStep)) {
      outcome.status = SimulationStatus::kAbandoned;
      break;
    }
    dWorldQuickStep(scene.world(), physics.time_step_s);
    dJointGroupEmpty(scene.contacts());
    outcome.steps_simulated = step + 1;
    if (watchers.steps) {
      ReadPoses(robot, poses);
      watchers.steps->Stepped(step + 1, poses);
    }
    if (IsUnstable(robot, physics.instability_limit_m)) {
      outcome.status = SimulationStatus::kUnstable;
      break;
    }
  }
  outcome.end_com = CenterOfMass(robot);
  outcome.scenery_contacts = contacts.scenery();
  outcome.part_contacts = contacts.between_parts();
  outcome.fitness = outcome.status == SimulationStatus::kOk
                        ? TaskFitness(physics.task, outcome.start_com, outcome.end_com)
                        : 0.0;
}

void Run(const SimulationModel& model, const Watchers& watchers, SimulationOutcome& outcome) {
  if (MayEnter(watchers.phases, SimulationPhase::kBuild)) {
    SimulationData data(model);
    StepScene(model, data, watchers, outcome);
  } else {
    outcome.status = SimulationStatus::kAbandoned;
  }
  if (watchers.phases) (void)watchers.phases->Enter(SimulationPhase::kDone);
}

// Run, with ODE's own failures as an unstable outcome (fitness 0) instead of an abort.
SimulationOutcome RunGuarded(const SimulationModel& model, const Watchers& watchers) {
  SimulationOutcome outcome;
  try {
    Run(model, watchers, outcome);
  } catch (const OdeError& e) {
    outcome.status = SimulationStatus::kUnstable;
    outcome.fitness = 0.0;
    outcome.ode_error = e.what();
    if (watchers.phases) (void)watchers.phases->Enter(SimulationPhase::kDone);
  }
  return outcome;
}

}  // namespace

double StartLift(const FoldedRibbon& ribbon, const PhysicsConfig& physics) {
  return LiftToDropHeight(ribbon, physics.drop_height_m, Terrain(physics.terrain));
}

double WalkingFitness(const Eigen::Vector3d& start, const Eigen::Vector3d& end) {
  return TaskFitness(Task::kDistance, start, end);
}

SimulationOutcome Simulate(const FoldedRibbon& ribbon, const PartContactModel& contacts,
                           const PhysicsConfig& physics, std::span<const MotorDrive> drives,
                           PhaseObserver* observer, StepObserver* steps) {
  return RunGuarded(
      {ribbon, contacts.collisions, contacts.overlap_tolerance_m, physics, drives, physics.steps},
      {observer, steps});
}

void ShowStartPose(const FoldedRibbon& ribbon, const PartContactModel& contacts,
                   const PhysicsConfig& physics, StepObserver& steps) {
  (void)RunGuarded({ribbon, contacts.collisions, contacts.overlap_tolerance_m, physics,
                    /*drives=*/{}, /*steps=*/0},
                   {nullptr, &steps});
}

}  // namespace ribo
