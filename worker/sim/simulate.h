// Simulate: one folded robot in ODE for a fixed number of steps, and its walking fitness.
// A pure function of its inputs: no clock, no files, no logging. ODE's random state is
// process-wide, so a process must simulate one robot at a time (it is reseeded per call).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <string>

#include "common/ribbon/geometry.h"
#include "common/ribbon/ribbon_config.h"
#include "common/sim/motor_drive.h"
#include "common/sim/physics_config.h"
#include "worker/sim/observers.h"

namespace ribo {

enum class SimulationStatus : std::uint8_t {
  kOk,
  kUnstable,   // A body position became NaN or left the instability limit, or ODE failed.
  kAbandoned,  // The PhaseObserver said stop: no fitness (0).
};

struct SimulationOutcome {
  SimulationStatus status = SimulationStatus::kOk;
  double fitness = 0.0;                // The task's score (eq. (1) by default) when kOk; else 0.
  Eigen::Vector3d start_com{0, 0, 0};  // Mass-weighted centre of mass at step 0. m.
  Eigen::Vector3d end_com{0, 0, 0};    // After the last step simulated. m.
  std::uint32_t steps_simulated = 0;
  std::string ode_error;  // ODE's message when ODE itself failed (kUnstable); else empty.
  // Contact joints made over all steps, with the ground or terrain and between parts: each is
  // three of QuickStep's constraint rows (docs/performance.md). For benchmarks.
  std::uint64_t scenery_contacts = 0;
  std::uint64_t part_contacts = 0;
};

// What decides which parts touch, beside physics.part_contacts: the ribbon's collision mode, and
// the fold check's tolerance, which says which pairs start inside each other.
struct PartContactModel {
  CollisionMode collisions = CollisionMode::kOn;
  double overlap_tolerance_m = FoldingConfig{}.overlap_tolerance_m;
};

// Builds one rigid body per part, hinge motors at the part boundaries, places the robot with its
// lowest point drop_height above the ground, and steps it. With CollisionMode::kOn segments of
// different parts collide as physics.part_contacts says (by default all but the two that meet
// at a hinge); with kOff only the ground does. Hinge j follows drives[j] (motor_drive.h).
// REQUIRES: ValidatePhysics(physics) passes; one drive per motor of the ribbon.
SimulationOutcome Simulate(const FoldedRibbon& ribbon, const PartContactModel& contacts,
                           const PhysicsConfig& physics, std::span<const MotorDrive> drives,
                           PhaseObserver* observer = nullptr, StepObserver* steps = nullptr);

// Builds the robot as Simulate does and shows it to `steps` at step 0 without stepping: the
// start pose of a robot that is not simulated (one the fold check rejects).
// REQUIRES: ValidatePhysics(physics) passes.
void ShowStartPose(const FoldedRibbon& ribbon, const PartContactModel& contacts,
                   const PhysicsConfig& physics, StepObserver& steps);

// How far the simulation raises the folded robot before the first step (along z): its lowest
// point to drop_height_m above the terrain under its footprint.
double StartLift(const FoldedRibbon& ribbon, const PhysicsConfig& physics);

// Eq. (1): horizontal distance between start and end minus the change in height.
double WalkingFitness(const Eigen::Vector3d& start, const Eigen::Vector3d& end);

}  // namespace ribo
