// Simulate: one folded robot in ODE for a fixed number of steps, and its walking fitness.
// A pure function of its inputs: no clock, no files, no logging. ODE's random state is
// process-wide, so a process must simulate one robot at a time (it is reseeded per call).
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "common/ribbon/geometry.h"
#include "common/ribbon/ribbon_config.h"
#include "worker/sim/physics_config.h"

namespace ribo {

enum class SimulationStatus : std::uint8_t {
  kOk,
  kUnstable,  // A body position became NaN or left the instability limit.
};

struct SimulationOutcome {
  SimulationStatus status = SimulationStatus::kOk;
  double fitness = 0.0;                // Eq. (1) when kOk; 0 when unstable.
  Eigen::Vector3d start_com{0, 0, 0};  // Mass-weighted centre of mass at step 0. m.
  Eigen::Vector3d end_com{0, 0, 0};    // After the last step simulated. m.
  std::uint32_t steps_simulated = 0;
};

// Where the simulation spends its time, for benchmarks: the simulation calls Enter as it moves
// from one phase to the next, and the observer may read a clock. Never needed for results.
enum class SimulationPhase : std::uint8_t { kBuild, kCollide, kStep, kDone };
class PhaseObserver {
 public:
  virtual ~PhaseObserver() = default;
  virtual void Enter(SimulationPhase phase) = 0;
};

// Builds one rigid body per part, hinge motors at the part boundaries, places the robot with its
// lowest point drop_height above the ground, and steps it. With CollisionMode::kOn segments of
// different parts collide (except the two that meet at a hinge); with kOff only the ground does.
// REQUIRES: ValidatePhysics(physics) passes.
SimulationOutcome Simulate(const FoldedRibbon& ribbon, CollisionMode collisions,
                           const PhysicsConfig& physics, PhaseObserver* observer = nullptr);

// Eq. (1): horizontal distance between start and end minus the change in height.
double WalkingFitness(const Eigen::Vector3d& start, const Eigen::Vector3d& end);

}  // namespace ribo
