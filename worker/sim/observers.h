// What a simulation shows the code that watches it: the phases it enters (for timings, and to
// stop it), and the robot as built and its poses step by step (for replays). Watching never
// changes an outcome.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "worker/sim/body_plan.h"

namespace ribo {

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

}  // namespace ribo
