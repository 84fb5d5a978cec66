// The ODE model of a folded ribbon robot: bodies, hinge servos, contacts, and the step loop.
#include "worker/sim/simulate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <numeric>
#include <vector>

#include "worker/sim/ode_scene.h"

namespace ribo {
namespace {

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr std::uint32_t kMaxContacts = 64;

void ToOde(const Eigen::Matrix3d& m, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[4 * i + j] = m(i, j);
    out[4 * i + 3] = 0;
  }
}

// Geom user data points at the geom's segment index; the ground carries none.
std::uint32_t SegmentOf(dGeomID geom) {
  return *static_cast<const std::uint32_t*>(dGeomGetData(geom));
}

struct CollisionContext {
  dWorldID world;
  dJointGroupID contacts;
  dGeomID ground;
  const PhysicsConfig* physics;
  std::uint32_t motor_spacing;
  bool parts_collide;
};

// Which pairs touch: everything with the ground; with collisions on, segments of different
// parts, except the two that meet at a hinge.
bool ShouldCollide(const CollisionContext& ctx, dGeomID a, dGeomID b) {
  if (a == ctx.ground || b == ctx.ground) return true;
  if (!ctx.parts_collide) return false;
  std::uint32_t i = SegmentOf(a);
  std::uint32_t j = SegmentOf(b);
  if (i > j) std::swap(i, j);
  const std::uint32_t k = ctx.motor_spacing;
  if (i / k == j / k) return false;            // Same rigid part.
  if (j == i + 1 && j % k == 0) return false;  // The pair joined by a hinge.
  return true;
}

void NearCallback(void* data, dGeomID a, dGeomID b) {
  const auto& ctx = *static_cast<const CollisionContext*>(data);
  if (!ShouldCollide(ctx, a, b)) return;
  std::array<dContact, kMaxContacts> contact{};
  const int n = dCollide(a, b, static_cast<int>(ctx.physics->max_contacts_per_pair),
                         &contact[0].geom, sizeof(dContact));
  const dBodyID body_a = dGeomGetBody(a);
  const dBodyID body_b = dGeomGetBody(b);
  for (int c = 0; c < n; ++c) {
    contact[c].surface.mode = 0;
    contact[c].surface.mu = ctx.physics->friction_mu;
    const dJointID joint = dJointCreateContact(ctx.world, ctx.contacts, &contact[c]);
    dJointAttach(joint, body_a, body_b);
  }
}

// Lifts the robot so that its lowest box corner is `drop_height` above z = 0.
double LiftToDropHeight(const FoldedRibbon& ribbon, double drop_height) {
  double lowest = INFINITY;
  for (const SegmentBox& box : ribbon.segments) {
    const double reach = box.axes.row(2).cwiseAbs().dot(ribbon.half_extents);
    lowest = std::min(lowest, box.center.z() - reach);
  }
  return drop_height - lowest;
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

}  // namespace

double WalkingFitness(const Eigen::Vector3d& start, const Eigen::Vector3d& end) {
  return std::hypot(start.x() - end.x(), start.y() - end.y()) - std::fabs(start.z() - end.z());
}

SimulationOutcome Simulate(const FoldedRibbon& ribbon, CollisionMode collisions,
                           const PhysicsConfig& physics, PhaseObserver* observer) {
  const auto enter = [observer](SimulationPhase phase) {
    if (observer) observer->Enter(phase);
  };
  enter(SimulationPhase::kBuild);
  OdeScene scene;
  dRandSetSeed(physics.ode_seed);  // QuickStep's constraint order draws from ODE's global RNG.
  dWorldSetGravity(scene.world(), 0, 0, physics.gravity_m_per_s2);
  dWorldSetERP(scene.world(), physics.erp);
  dWorldSetCFM(scene.world(), physics.cfm);
  dWorldSetQuickStepNumIterations(scene.world(), static_cast<int>(physics.quickstep_iterations));

  // One rigid body per part, its segments as box geoms at fixed offsets, its mass composed from
  // theirs and centred on the body's origin as ODE requires.
  const Eigen::Vector3d lift(0, 0, LiftToDropHeight(ribbon, physics.drop_height_m));
  const Eigen::Vector3d size = 2.0 * ribbon.half_extents;
  const std::uint32_t k = ribbon.motor_spacing;
  std::vector<std::uint32_t> segment_index(ribbon.segments.size());
  std::iota(segment_index.begin(), segment_index.end(), 0U);
  std::vector<dBodyID> bodies(ribbon.num_parts());
  std::vector<double> body_mass(ribbon.num_parts());
  for (std::uint32_t part = 0; part < ribbon.num_parts(); ++part) {
    dMass total;
    dMassSetZero(&total);
    for (std::uint32_t s = part * k; s < (part + 1) * k; ++s) {
      const SegmentBox& box = ribbon.segments[s];
      const Eigen::Vector3d c = box.center + lift;
      dMatrix3 r;
      ToOde(box.axes, r);
      dMass m;
      dMassSetBox(&m, physics.density_kg_per_m3, size.x(), size.y(), size.z());
      dMassRotate(&m, r);
      dMassTranslate(&m, c.x(), c.y(), c.z());
      dMassAdd(&total, &m);
    }
    const Eigen::Vector3d com(total.c[0], total.c[1], total.c[2]);
    dMassTranslate(&total, -com.x(), -com.y(), -com.z());
    const dBodyID body = dBodyCreate(scene.world());
    dBodySetPosition(body, com.x(), com.y(), com.z());
    dBodySetMass(body, &total);
    for (std::uint32_t s = part * k; s < (part + 1) * k; ++s) {
      const SegmentBox& box = ribbon.segments[s];
      const Eigen::Vector3d c = box.center + lift;
      dMatrix3 r;
      ToOde(box.axes, r);
      const dGeomID geom = dCreateBox(scene.space(), size.x(), size.y(), size.z());
      dGeomSetData(geom, &segment_index[s]);
      dGeomSetBody(geom, body);
      dGeomSetOffsetWorldPosition(geom, c.x(), c.y(), c.z());
      dGeomSetOffsetWorldRotation(geom, r);
    }
    bodies[part] = body;
    body_mass[part] = total.mass;
  }

  // Hinge motor j joins parts j and j + 1 about the width axis at their shared edge.
  std::vector<dJointID> hinges;
  hinges.reserve(ribbon.motors.size());
  const double stop = physics.joint_stop_deg * kDegree;
  for (std::uint32_t j = 0; j < ribbon.motors.size(); ++j) {
    const Motor& motor = ribbon.motors[j];
    const Eigen::Vector3d anchor = motor.anchor + lift;
    const dJointID hinge = dJointCreateHinge(scene.world(), nullptr);
    dJointAttach(hinge, bodies[j], bodies[j + 1]);
    dJointSetHingeAnchor(hinge, anchor.x(), anchor.y(), anchor.z());
    dJointSetHingeAxis(hinge, motor.axis.x(), motor.axis.y(), motor.axis.z());
    dJointSetHingeParam(hinge, dParamLoStop, -stop);
    dJointSetHingeParam(hinge, dParamHiStop, stop);
    dJointSetHingeParam(hinge, dParamFMax, physics.max_torque_n_m);
    hinges.push_back(hinge);
  }

  CollisionContext ctx{scene.world(),
                       scene.contacts(),
                       scene.ground(),
                       &physics,
                       k,
                       collisions == CollisionMode::kOn};
  SimulationOutcome outcome;
  outcome.start_com = CenterOfMass(bodies, body_mass);
  const double limit = physics.target_limit_deg * kDegree;
  for (std::uint32_t step = 0; step < physics.steps; ++step) {
    // Servo every hinge towards its sine target.
    for (std::uint32_t j = 0; j < hinges.size(); ++j) {
      const double phase =
          physics.angular_frequency_rad_per_step * step + j * physics.phase_offset_rad;
      const double target = std::clamp(physics.amplitude_rad * std::sin(phase), -limit, limit);
      const double angle = dJointGetHingeAngle(hinges[j]);
      dJointSetHingeParam(hinges[j], dParamVel, physics.servo_gain_per_s * (target - angle));
    }
    enter(SimulationPhase::kCollide);
    dSpaceCollide(scene.space(), &ctx, &NearCallback);
    enter(SimulationPhase::kStep);
    dWorldQuickStep(scene.world(), physics.time_step_s);
    dJointGroupEmpty(scene.contacts());
    outcome.steps_simulated = step + 1;
    if (IsUnstable(bodies, physics.instability_limit_m)) {
      outcome.status = SimulationStatus::kUnstable;
      break;
    }
  }
  outcome.end_com = CenterOfMass(bodies, body_mass);
  outcome.fitness = outcome.status == SimulationStatus::kOk
                        ? WalkingFitness(outcome.start_com, outcome.end_com)
                        : 0.0;
  enter(SimulationPhase::kDone);
  return outcome;
}

}  // namespace ribo
