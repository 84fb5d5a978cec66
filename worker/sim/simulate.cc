// The ODE model of a folded ribbon robot: bodies, hinge servos, contacts, and the step loop.
#include "worker/sim/simulate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "common/sim/hinge_drive.h"
#include "worker/sim/body_plan.h"
#include "worker/sim/broad_phase.h"
#include "worker/sim/ode_scene.h"
#include "worker/sim/ode_terrain.h"

namespace ribo {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

void ToOde(const Eigen::Matrix3d& m, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[4 * i + j] = m(i, j);
    out[4 * i + 3] = 0;
  }
}

// Geom user data points at the geom's PartBox; the ground and the terrain carry none.
const PartBox& BoxOf(dGeomID geom) { return *static_cast<const PartBox*>(dGeomGetData(geom)); }
bool IsScenery(dGeomID geom) { return dGeomGetData(geom) == nullptr; }

// Turns the touching points of two geoms into contact joints for this step.
class ContactMaker {
 public:
  ContactMaker(dWorldID world, dJointGroupID group, const PhysicsConfig& physics)
      : world_(world), group_(group), physics_(physics), buffer_(physics.max_contacts_per_pair) {}

  void Touch(dGeomID a, dGeomID b) {
    const int n =
        dCollide(a, b, static_cast<int>(buffer_.size()), &buffer_[0].geom, sizeof(dContact));
    if (n == 0) return;  // Most pairs the broad phase passes do not touch.
    const dBodyID body_a = dGeomGetBody(a);
    const dBodyID body_b = dGeomGetBody(b);
    (IsScenery(a) || IsScenery(b) ? scenery_ : between_parts_) += static_cast<std::uint64_t>(n);
    for (int c = 0; c < n; ++c) {
      dContact& contact = buffer_[static_cast<std::size_t>(c)];
      contact.surface.mode = 0;
      contact.surface.mu = physics_.friction_mu;
      const dJointID joint = dJointCreateContact(world_, group_, &contact);
      dJointAttach(joint, body_a, body_b);
    }
  }

  // Contact joints made so far, with scenery and between parts.
  std::uint64_t scenery() const { return scenery_; }
  std::uint64_t between_parts() const { return between_parts_; }

 private:
  dWorldID world_;
  dJointGroupID group_;
  const PhysicsConfig& physics_;
  std::vector<dContact> buffer_;  // Reused: dCollide fills the geometry, Touch the surface.
  std::uint64_t scenery_ = 0;
  std::uint64_t between_parts_ = 0;
};

// The reference engine's near callback over ODE's hash space.
struct SpaceCallbackContext {
  ContactMaker* contacts;
  bool parts_collide;
};

void NearCallback(void* data, dGeomID a, dGeomID b) {
  const auto& ctx = *static_cast<const SpaceCallbackContext*>(data);
  // The ground, and any terrain geom: they touch the robot's boxes, never each other.
  const bool with_ground = IsScenery(a) || IsScenery(b);
  if (IsScenery(a) && IsScenery(b)) return;
  if (with_ground || (ctx.parts_collide && BoxesMayTouch(BoxOf(a), BoxOf(b)))) {
    ctx.contacts->Touch(a, b);
  }
}

// The fast engine's contact search: bounds of every geom, then the broad phase's candidates.
class BroadPhaseContacts {
 public:
  BroadPhaseContacts(const std::vector<PartBox>& boxes, const std::vector<dGeomID>& geoms,
                     dGeomID ground, const OdeTerrain& terrain, bool parts_collide)
      : broad_(boxes, parts_collide),
        geoms_(geoms),
        ground_(ground),
        terrain_(terrain),
        bounds_(geoms.size()) {
    grounded_.reserve(geoms.size());
  }

  void Collide(ContactMaker& contacts) {
    for (std::size_t i = 0; i < geoms_.size(); ++i) dGeomGetAABB(geoms_[i], bounds_[i].data());
    broad_.FindGrounded(bounds_, 0.0, &grounded_);
    for (std::uint32_t i : grounded_) contacts.Touch(geoms_[i], ground_);
    if (!terrain_.empty()) {
      for (std::size_t i = 0; i < geoms_.size(); ++i) {
        near_.clear();
        terrain_.Near(bounds_[i], &near_);
        for (dGeomID scenery : near_) contacts.Touch(geoms_[i], scenery);
      }
    }
    broad_.FindPairs(bounds_, &pairs_);
    for (const auto& [i, j] : pairs_) contacts.Touch(geoms_[i], geoms_[j]);
  }

 private:
  BroadPhase broad_;
  const std::vector<dGeomID>& geoms_;
  dGeomID ground_;
  const OdeTerrain& terrain_;
  std::vector<dGeomID> near_;  // Scratch: the terrain geoms near one box.
  std::vector<Aabb> bounds_;
  std::vector<std::uint32_t> grounded_;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs_;
};

// Lifts the robot so that its lowest box corner is `drop_height` above z = 0, or on other
// terrain above the terrain's highest point under the robot's footprint.
double LiftToDropHeight(const FoldedRibbon& ribbon, double drop_height, const Terrain& terrain) {
  double lowest = INFINITY;
  for (const SegmentBox& box : ribbon.segments) {
    lowest = std::min(lowest, box.center.z() - box.axes.row(2).cwiseAbs().dot(ribbon.half_extents));
  }
  if (terrain.config().kind == TerrainKind::kFlat) return drop_height - lowest;
  // Only off the plane does the footprint matter.
  Eigen::Vector3d low = Eigen::Vector3d::Constant(INFINITY);
  Eigen::Vector3d high = Eigen::Vector3d::Constant(-INFINITY);
  for (const SegmentBox& box : ribbon.segments) {
    const Eigen::Vector3d reach = box.axes.cwiseAbs() * ribbon.half_extents;
    low = low.cwiseMin(box.center - reach);
    high = high.cwiseMax(box.center + reach);
  }
  return terrain.MaxHeightIn(low.x(), high.x(), low.y(), high.y()) + drop_height - lowest;
}

Eigen::Vector3d CenterOfMass(const std::vector<dBodyID>& bodies, const std::vector<double>& mass) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const dReal* p = dBodyGetPosition(bodies[b]);
    sum += mass[b] * Eigen::Vector3d(p[0], p[1], p[2]);
    total += mass[b];
  }
  return sum / total;
}

bool IsUnstable(const std::vector<dBodyID>& bodies, double limit) {
  for (dBodyID body : bodies) {
    const dReal* p = dBodyGetPosition(body);
    for (int i = 0; i < 3; ++i) {
      if (!(std::fabs(p[i]) <= limit)) return true;  // Also true for NaN.
    }
  }
  return false;
}

// The robot as built, in body frames, for a step observer. Bodies start unrotated, so a point's
// body-frame coordinates are its world coordinates minus the body's position.
BuiltRobot DescribeRobot(const FoldedRibbon& ribbon, const std::vector<PartBox>& boxes,
                         const Eigen::Vector3d& lift, const std::vector<dBodyID>& bodies) {
  const auto position = [&bodies](std::uint32_t b) {
    const dReal* p = dBodyGetPosition(bodies[b]);
    return Eigen::Vector3d(p[0], p[1], p[2]);
  };
  BuiltRobot robot;
  robot.boxes = boxes;
  for (PartBox& box : robot.boxes) box.center += lift - position(box.part);
  for (std::uint32_t j = 0; j < ribbon.motors.size(); ++j) {
    const Eigen::Vector3d anchor = ribbon.motors[j].anchor + lift;
    robot.hinges.push_back(
        {j, j + 1, anchor - position(j), anchor - position(j + 1), ribbon.motors[j].axis});
  }
  return robot;
}

void ReportPoses(const std::vector<dBodyID>& bodies, std::uint32_t step,
                 std::vector<BodyPose>& poses, StepObserver& observer) {
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const dReal* p = dBodyGetPosition(bodies[b]);
    const dReal* q = dBodyGetQuaternion(bodies[b]);
    poses[b].position = Eigen::Vector3d(p[0], p[1], p[2]);
    poses[b].quaternion = {q[0], q[1], q[2], q[3]};
  }
  observer.Stepped(step, poses);
}

// The robot as built in ODE: one rigid body per part, its boxes as geoms, the hinge motors.
struct OdeRobot {
  Eigen::Vector3d lift;         // Added to the folded coordinates to drop the robot.
  std::vector<PartBox> boxes;   // Geom data points into this; it must not move.
  std::vector<dGeomID> geoms;   // By box.
  std::vector<dBodyID> bodies;  // By part.
  std::vector<double> body_mass;
  std::vector<dJointID> hinges;  // Hinge j joins parts j and j + 1.
};

void ConfigureWorld(OdeScene& scene, const PhysicsConfig& physics) {
  dRandSetSeed(physics.ode_seed);  // QuickStep's constraint order draws from ODE's global RNG.
  dWorldSetGravity(scene.world(), 0, 0, physics.gravity_m_per_s2);
  dWorldSetERP(scene.world(), physics.erp);
  dWorldSetCFM(scene.world(), physics.cfm);
  dWorldSetQuickStepNumIterations(scene.world(), static_cast<int>(physics.quickstep_iterations));
}

// A box's pose and size in the world, in ODE's terms.
struct BoxPose {
  Eigen::Vector3d center;
  Eigen::Vector3d size;
  dMatrix3 rotation;
};

BoxPose PoseOf(const PartBox& box, const Eigen::Vector3d& lift) {
  BoxPose pose{box.center + lift, 2.0 * box.half_extents, {}};
  ToOde(box.axes, pose.rotation);
  return pose;
}

// Each part's mass is composed from its boxes' and centred on the body's origin, as ODE
// requires; its boxes become geoms at fixed offsets from the body.
void BuildBodies(OdeScene& scene, const FoldedRibbon& ribbon, const PhysicsConfig& physics,
                 OdeRobot& robot) {
  robot.geoms.resize(robot.boxes.size());
  robot.bodies.resize(ribbon.num_parts());
  robot.body_mass.resize(ribbon.num_parts());
  std::vector<BoxPose> poses;
  std::size_t next_box = 0;
  for (std::uint32_t part = 0; part < ribbon.num_parts(); ++part) {
    const std::size_t first_box = next_box;
    while (next_box < robot.boxes.size() && robot.boxes[next_box].part == part) ++next_box;
    poses.clear();
    for (std::size_t b = first_box; b < next_box; ++b) {
      poses.push_back(PoseOf(robot.boxes[b], robot.lift));
    }
    dMass total;
    dMassSetZero(&total);
    for (const BoxPose& pose : poses) {
      dMass m;
      dMassSetBox(&m, physics.density_kg_per_m3, pose.size.x(), pose.size.y(), pose.size.z());
      dMassRotate(&m, pose.rotation);
      dMassTranslate(&m, pose.center.x(), pose.center.y(), pose.center.z());
      dMassAdd(&total, &m);
    }
    const Eigen::Vector3d com(total.c[0], total.c[1], total.c[2]);
    dMassTranslate(&total, -com.x(), -com.y(), -com.z());
    const dBodyID body = dBodyCreate(scene.world());
    dBodySetPosition(body, com.x(), com.y(), com.z());
    dBodySetMass(body, &total);
    for (std::size_t b = first_box; b < next_box; ++b) {
      const BoxPose& pose = poses[b - first_box];
      const dGeomID geom = scene.AddBox(pose.size.x(), pose.size.y(), pose.size.z());
      dGeomSetData(geom, &robot.boxes[b]);
      dGeomSetBody(geom, body);
      dGeomSetOffsetWorldPosition(geom, pose.center.x(), pose.center.y(), pose.center.z());
      dGeomSetOffsetWorldRotation(geom, pose.rotation);
      robot.geoms[b] = geom;
    }
    robot.bodies[part] = body;
    robot.body_mass[part] = total.mass;
  }
}

// Hinge motor j joins parts j and j + 1 about the width axis at their shared edge.
void BuildHinges(OdeScene& scene, const FoldedRibbon& ribbon, const PhysicsConfig& physics,
                 OdeRobot& robot) {
  robot.hinges.reserve(ribbon.motors.size());
  const double stop = physics.joint_stop_deg * kDegree;
  for (std::uint32_t j = 0; j < ribbon.motors.size(); ++j) {
    const Motor& motor = ribbon.motors[j];
    const Eigen::Vector3d anchor = motor.anchor + robot.lift;
    const dJointID hinge = dJointCreateHinge(scene.world(), nullptr);
    dJointAttach(hinge, robot.bodies[j], robot.bodies[j + 1]);
    dJointSetHingeAnchor(hinge, anchor.x(), anchor.y(), anchor.z());
    dJointSetHingeAxis(hinge, motor.axis.x(), motor.axis.y(), motor.axis.z());
    dJointSetHingeParam(hinge, dParamLoStop, -stop);
    dJointSetHingeParam(hinge, dParamHiStop, stop);
    dJointSetHingeParam(hinge, dParamFMax, physics.max_torque_n_m);
    robot.hinges.push_back(hinge);
  }
}

// The scene: the world configured, the robot dropped to its start height.
void BuildScene(OdeScene& scene, const FoldedRibbon& ribbon, const PhysicsConfig& physics,
                const Terrain& terrain, OdeRobot& robot) {
  ConfigureWorld(scene, physics);
  const bool reference = physics.engine == SimulationEngine::kReference;
  robot.lift = Eigen::Vector3d(0, 0, LiftToDropHeight(ribbon, physics.drop_height_m, terrain));
  robot.boxes =
      PlanBoxes(ribbon, reference ? BoxPlan::kOnePerSegment : BoxPlan::kStraightRunsMerged);
  BuildBodies(scene, ribbon, physics, robot);
  BuildHinges(scene, ribbon, physics, robot);
}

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

// Steps the built scene `steps` times (0: observe the start only), filling `outcome` as it
// goes so that what was reached is known when ODE throws or the observer stops it.
void StepScene(OdeScene& scene, const FoldedRibbon& ribbon, const OdeRobot& robot,
               const OdeTerrain& terrain, CollisionMode collisions, const PhysicsConfig& physics,
               std::span<const MotorDrive> drives, std::uint32_t steps, PhaseObserver* observer,
               StepObserver* step_observer, SimulationOutcome& outcome) {
  const bool reference = physics.engine == SimulationEngine::kReference;
  const bool parts_collide = collisions == CollisionMode::kOn;
  ContactMaker contacts(scene.world(), scene.contacts(), physics);
  SpaceCallbackContext space_ctx{&contacts, parts_collide};
  BroadPhaseContacts broad(robot.boxes, robot.geoms, scene.ground(), terrain, parts_collide);
  outcome.start_com = CenterOfMass(robot.bodies, robot.body_mass);
  std::vector<BodyPose> poses;
  if (step_observer) {
    step_observer->Built(DescribeRobot(ribbon, robot.boxes, robot.lift, robot.bodies));
    poses.resize(robot.bodies.size());
    ReportPoses(robot.bodies, 0, poses, *step_observer);
  }
  for (std::uint32_t step = 0; step < steps; ++step) {
    Actuate(robot.hinges, drives, physics, step);
    if (!MayEnter(observer, SimulationPhase::kCollide)) {
      outcome.status = SimulationStatus::kAbandoned;
      break;
    }
    if (reference) {
      dSpaceCollide(scene.space(), &space_ctx, &NearCallback);
    } else {
      broad.Collide(contacts);
    }
    if (!MayEnter(observer, SimulationPhase::kStep)) {
      outcome.status = SimulationStatus::kAbandoned;
      break;
    }
    dWorldQuickStep(scene.world(), physics.time_step_s);
    dJointGroupEmpty(scene.contacts());
    outcome.steps_simulated = step + 1;
    if (step_observer) ReportPoses(robot.bodies, step + 1, poses, *step_observer);
    if (IsUnstable(robot.bodies, physics.instability_limit_m)) {
      outcome.status = SimulationStatus::kUnstable;
      break;
    }
  }
  outcome.end_com = CenterOfMass(robot.bodies, robot.body_mass);
  outcome.scenery_contacts = contacts.scenery();
  outcome.part_contacts = contacts.between_parts();
  outcome.fitness = outcome.status == SimulationStatus::kOk
                        ? TaskFitness(physics.task, outcome.start_com, outcome.end_com)
                        : 0.0;
}

void Run(const FoldedRibbon& ribbon, CollisionMode collisions, const PhysicsConfig& physics,
         std::span<const MotorDrive> drives, std::uint32_t steps, PhaseObserver* observer,
         StepObserver* step_observer, SimulationOutcome& outcome) {
  if (MayEnter(observer, SimulationPhase::kBuild)) {
    OdeScene scene(/*with_space=*/physics.engine == SimulationEngine::kReference);
    const Terrain terrain(physics.terrain);
    const OdeTerrain ode_terrain(scene, terrain);
    OdeRobot robot;
    BuildScene(scene, ribbon, physics, terrain, robot);
    StepScene(scene, ribbon, robot, ode_terrain, collisions, physics, drives, steps, observer,
              step_observer, outcome);
  } else {
    outcome.status = SimulationStatus::kAbandoned;
  }
  if (observer) (void)observer->Enter(SimulationPhase::kDone);
}

// Run, with ODE's own failures as an unstable outcome (fitness 0) instead of an abort.
SimulationOutcome RunGuarded(const FoldedRibbon& ribbon, CollisionMode collisions,
                             const PhysicsConfig& physics, std::span<const MotorDrive> drives,
                             std::uint32_t steps, PhaseObserver* observer,
                             StepObserver* step_observer) {
  SimulationOutcome outcome;
  try {
    Run(ribbon, collisions, physics, drives, steps, observer, step_observer, outcome);
  } catch (const OdeError& e) {
    outcome.status = SimulationStatus::kUnstable;
    outcome.fitness = 0.0;
    outcome.ode_error = e.what();
    if (observer) (void)observer->Enter(SimulationPhase::kDone);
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

SimulationOutcome Simulate(const FoldedRibbon& ribbon, CollisionMode collisions,
                           const PhysicsConfig& physics, std::span<const MotorDrive> drives,
                           PhaseObserver* observer, StepObserver* steps) {
  return RunGuarded(ribbon, collisions, physics, drives, physics.steps, observer, steps);
}

void ShowStartPose(const FoldedRibbon& ribbon, CollisionMode collisions,
                   const PhysicsConfig& physics, StepObserver& steps) {
  (void)RunGuarded(ribbon, collisions, physics, /*drives=*/{}, /*steps=*/0, nullptr, &steps);
}

}  // namespace ribo
