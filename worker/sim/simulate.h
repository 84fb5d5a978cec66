// Simulate: one folded robot in ODE for a fixed number of steps, and its walking fitness.
// A pure function of its inputs: no clock, no files, no logging. ODE's random state is
// process-wide, so a process must simulate one robot at a time (it is reseeded per call).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/ribbon/geometry.h"
#include "common/ribbon/ribbon_config.h"
#include "common/sim/motor_drive.h"
#include "common/sim/physics_config.h"
#include "worker/sim/body_plan.h"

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

// Where the simulation spends its time, for benchmarks, and whether it goes on: the simulation
// calls Enter as it moves from one phase to the next (twice a step), and the observer may read
// a clock. Never needed for results. An observer ends an evaluation early by answering kStop
// (the worker does when told to stop): the phase is not entered, the outcome is kAbandoned, and
// Enter(kDone) follows, whose answer is ignored. An observer that always goes on changes
// nothing in the outcome.
enum class SimulationPhase : std::uint8_t { kBuild, kCollide, kStep, kDone };
enum class PhaseVerdict : std::uint8_t { kGoOn, kStop };
class PhaseObserver {
 public:
  virtual ~PhaseObserver() = default;
  [[nodiscard]] virtual PhaseVerdict Enter(SimulationPhase phase) = 0;
};

// A hinge as built, for observers: the bodies it joins and where, in each body's own frame.
struct BuiltHinge {
  std::uint32_t first_body = 0;                             // Part j.
  std::uint32_t second_body = 0;                            // Part j + 1.
  Eigen::Vector3d first_anchor = Eigen::Vector3d::Zero();   // In the first body's frame. m.
  Eigen::Vector3d second_anchor = Eigen::Vector3d::Zero();  // In the second body's frame. m.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitY();          // In the first body's frame.
};

// The robot as the simulation built it: body b is part b, its origin at the part's centre of
// mass, its frame aligned with the world's at the start (ODE's identity rotation).
struct BuiltRobot {
  std::vector<PartBox> boxes;  // The geoms the engine simulates, `center` in its body's frame.
  std::vector<BuiltHinge> hinges;
};

// A body's pose in the world frame, as ODE reports it.
struct BodyPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // Of the body's origin. m.
  std::array<double, 4> quaternion = {1, 0, 0, 0};     // w, x, y, z (ODE's order).
};

// Watches the robot move, for replays. The simulation only reads its state for the observer, so
// a run with an observer gives the same outcome bit for bit as one without.
class StepObserver {
 public:
  virtual ~StepObserver() = default;
  // Once, after the robot is built and before the first step.
  virtual void Built(const BuiltRobot& robot) = 0;
  // After `step` steps, every body's pose: step 0 is the start, then every step up to and
  // including the last simulated (also the one that found the robot unstable).
  virtual void Stepped(std::uint32_t step, const std::vector<BodyPose>& poses) = 0;
};

// Builds one rigid body per part, hinge motors at the part boundaries, places the robot with its
// lowest point drop_height above the ground, and steps it. With CollisionMode::kOn segments of
// different parts collide (except the two that meet at a hinge); with kOff only the ground does.
// Hinge j follows drives[j] (motor_drive.h).
// REQUIRES: ValidatePhysics(physics) passes; one drive per motor of the ribbon.
SimulationOutcome Simulate(const FoldedRibbon& ribbon, CollisionMode collisions,
                           const PhysicsConfig& physics, std::span<const MotorDrive> drives,
                           PhaseObserver* observer = nullptr, StepObserver* steps = nullptr);

// Builds the robot as Simulate does and shows it to `steps` at step 0 without stepping: the
// start pose of a robot that is not simulated (one the fold check rejects).
// REQUIRES: ValidatePhysics(physics) passes.
void ShowStartPose(const FoldedRibbon& ribbon, CollisionMode collisions,
                   const PhysicsConfig& physics, StepObserver& steps);

// How far the simulation raises the folded robot before the first step (along z): its lowest
// point to drop_height_m above the terrain under its footprint.
double StartLift(const FoldedRibbon& ribbon, const PhysicsConfig& physics);

// Eq. (1): horizontal distance between start and end minus the change in height.
double WalkingFitness(const Eigen::Vector3d& start, const Eigen::Vector3d& end);

}  // namespace ribo
