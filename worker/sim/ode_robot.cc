#include "worker/sim/ode_robot.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace ribo {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

void ToOde(const Eigen::Matrix3d& m, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[4 * i + j] = m(i, j);
    out[4 * i + 3] = 0;
  }
}

Eigen::Vector3d PositionOf(dBodyID body) {
  const dReal* p = dBodyGetPosition(body);
  return {p[0], p[1], p[2]};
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

}  // namespace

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

void BuildRobot(OdeScene& scene, const FoldedRibbon& ribbon, const PhysicsConfig& physics,
                const Terrain& terrain, OdeRobot& robot) {
  const bool reference = physics.engine == SimulationEngine::kReference;
  robot.lift = Eigen::Vector3d(0, 0, LiftToDropHeight(ribbon, physics.drop_height_m, terrain));
  robot.boxes =
      PlanBoxes(ribbon, reference ? BoxPlan::kOnePerSegment : BoxPlan::kStraightRunsMerged);
  BuildBodies(scene, ribbon, physics, robot);
  BuildHinges(scene, ribbon, physics, robot);
}

Eigen::Vector3d CenterOfMass(const OdeRobot& robot) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double total = 0.0;
  for (std::size_t b = 0; b < robot.bodies.size(); ++b) {
    sum += robot.body_mass[b] * PositionOf(robot.bodies[b]);
    total += robot.body_mass[b];
  }
  return sum / total;
}

bool IsUnstable(const OdeRobot& robot, double limit) {
  for (dBodyID body : robot.bodies) {
    const dReal* p = dBodyGetPosition(body);
    for (int i = 0; i < 3; ++i) {
      if (!(std::fabs(p[i]) <= limit)) return true;  // Also true for NaN.
    }
  }
  return false;
}

// Bodies start unrotated, so a point's body-frame coordinates are its world coordinates minus
// the body's position.
BuiltRobot DescribeRobot(const FoldedRibbon& ribbon, const OdeRobot& robot) {
  BuiltRobot built;
  built.boxes = robot.boxes;
  for (PartBox& box : built.boxes) box.center += robot.lift - PositionOf(robot.bodies[box.part]);
  for (std::uint32_t j = 0; j < ribbon.motors.size(); ++j) {
    const Eigen::Vector3d anchor = ribbon.motors[j].anchor + robot.lift;
    built.hinges.push_back({j, j + 1, anchor - PositionOf(robot.bodies[j]),
                            anchor - PositionOf(robot.bodies[j + 1]), ribbon.motors[j].axis});
  }
  return built;
}

void ReadPoses(const OdeRobot& robot, std::vector<BodyPose>& poses) {
  for (std::size_t b = 0; b < robot.bodies.size(); ++b) {
    const dReal* q = dBodyGetQuaternion(robot.bodies[b]);
    poses[b].position = PositionOf(robot.bodies[b]);
    poses[b].quaternion = {q[0], q[1], q[2], q[3]};
  }
}

}  // namespace ribo
