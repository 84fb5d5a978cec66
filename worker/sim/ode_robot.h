// OdeRobot: a folded ribbon built in an ODE scene (one rigid body per part, its boxes as geoms,
// a hinge servo at each part boundary), dropped to its start height, and what is read of it as
// it moves: its centre of mass, whether it left the stable range, the poses observers see.
#pragma once

#include <ode/ode.h>

#include <Eigen/Core>
#include <vector>

#include "common/ribbon/geometry.h"
#include "common/sim/physics_config.h"
#include "common/sim/terrain.h"
#include "worker/sim/body_plan.h"
#include "worker/sim/observers.h"
#include "worker/sim/ode_scene.h"

namespace ribo {

struct OdeRobot {
  Eigen::Vector3d lift = Eigen::Vector3d::Zero();  // Added to the folded coordinates to drop it.
  std::vector<PartBox> boxes;     // Geom data points into this; it must not move once built.
  std::vector<dGeomID> geoms;     // By box.
  std::vector<dBodyID> bodies;    // By part.
  std::vector<double> body_mass;  // By part. kg.
  std::vector<dJointID> hinges;   // Hinge j joins parts j and j + 1.
};

// How far to raise the folded robot (along z) so that its lowest box corner is `drop_height`
// above z = 0, or on other terrain above the terrain's highest point under its footprint.
double LiftToDropHeight(const FoldedRibbon& ribbon, double drop_height, const Terrain& terrain);

// Builds `ribbon` in `scene` into `robot` (empty), lifted to physics.drop_height_m: each part's
// mass composed from its boxes and centred on its body's origin, as ODE requires; the boxes as
// geoms at fixed offsets from their body; hinge j about the width axis at the shared edge of
// parts j and j + 1, within the joint stops and the motors' torque.
void BuildRobot(OdeScene& scene, const FoldedRibbon& ribbon, const PhysicsConfig& physics,
                const Terrain& terrain, OdeRobot& robot);

// The mass-weighted centre of the bodies, where ODE has them now.
Eigen::Vector3d CenterOfMass(const OdeRobot& robot);

// Whether a body's position has left [-limit, limit] on some axis, or is not a number.
bool IsUnstable(const OdeRobot& robot, double limit);

// The robot as built, in body frames, for a step observer. REQUIRES: not yet stepped.
BuiltRobot DescribeRobot(const FoldedRibbon& ribbon, const OdeRobot& robot);

// Every body's pose now into `poses` (one per body).
void ReadPoses(const OdeRobot& robot, std::vector<BodyPose>& poses);

}  // namespace ribo
