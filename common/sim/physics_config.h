// PhysicsConfig: the numbers of the ODE simulation and the actuation (docs/model.md "Actuation",
// "Simulation"). Defaults are those of docs/model.md and match proto/ribo/v1/ribo.proto.
#pragma once

#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "common/sim/motor_drive.h"
#include "common/sim/terrain.h"
#include "common/util/result.h"

namespace ribo {

// How the robot is built in ODE and how contacts are found (docs/model.md "Engines"): the same
// model, differing in how many contact points a straight run lying on something produces.
enum class SimulationEngine : std::uint8_t {
  // Each straight run of a part is one box (the same solid as its segments), and contacts come
  // from a broad phase over part and box bounds (broad_phase.h) with no allocation per step.
  kFast,
  // One box geom per segment in ODE's hash space with a near callback: the straightforward
  // build, kept to check the fast engine against.
  kReference,
};

// Input-sanity limits: far above any experiment, low enough that no job can hold a worker for
// hours (a job comes from the network). 1,000,000 steps is 10,000 s of simulated time at 0.01 s.
inline constexpr std::uint32_t kMaxSteps = 1000000;
inline constexpr std::uint32_t kMaxQuickstepIterations = 1000;
inline constexpr std::uint32_t kMaxSolverSeeds = 64;

// How a hinge motor follows its sine (docs/model.md "Actuation").
enum class Drive : std::uint8_t {
  // The sine is an angle target: velocity = servo_gain * (clamp(A sin, +-limit) - angle).
  kAngleTarget,
  // The sine is the motor's velocity, A sin in rad/s (times the drive's limit scale), under the
  // same maximum torque and joint stops; target_limit_deg and servo_gain_per_s are unused.
  kVelocitySine,
};

// Which contacts parts make with each other with collisions on (docs/model.md "Collisions").
// "Overlapping" pairs interpenetrate by more than the fold check's tolerance in the folded pose.
enum class PartContacts : std::uint8_t {
  kAllParts,           // Every pair but the segments that meet at a hinge (model version 2).
  kOverlapsIgnored,    // As kAllParts; overlapping pairs make no contacts.
  kOverlapsUnpushed,   // As kAllParts; overlapping pairs' contacts have no error correction.
  kNeighboursIgnored,  // As kAllParts; parts one motor apart never collide.
  kGroundOnly,         // No contacts between parts.
};

struct PhysicsConfig {
  double density_kg_per_m3 = 0.1;  // Of every segment (paper, Table 1).

  // Hinge j's target: clamp(amplitude * sin(w * step + j * phase_offset), +-target_limit) for
  // the paper's antiphase gait; with kCppnPhase the CPPN sets each hinge's phase and limit
  // scale instead (motor_drive.h), and phase_offset_rad is unused.
  Controller controller = Controller::kAntiphase;
  Drive drive = Drive::kAngleTarget;
  double amplitude_rad = 5.0;                    // The paper's "5 sin(t)".
  double angular_frequency_rad_per_step = 0.03;  // w.
  double phase_offset_rad = std::numbers::pi;    // Consecutive hinges in antiphase.
  double target_limit_deg = 45.0;
  double servo_gain_per_s = 9.0;  // Hinge velocity = gain * (target - angle).
  double max_torque_n_m = 5.0;    // dParamFMax.
  double joint_stop_deg = 45.0;   // Hinge stops at +-this.

  std::uint32_t steps = 1500;
  double time_step_s = 0.01;
  double gravity_m_per_s2 = -9.8;  // Along z.
  double erp = 0.1;
  double cfm = 1e-4;
  double friction_mu = std::numeric_limits<double>::infinity();
  double drop_height_m = 0.01;              // Lowest point above the ground at step 0.
  double instability_limit_m = 1e4;         // A body beyond this, or NaN: the run is unstable.
  std::uint32_t quickstep_iterations = 20;  // ODE's default for dWorldQuickStep.
  std::uint32_t max_contacts_per_pair = 4;  // Contact points dCollide may return per geom pair.
  std::uint32_t ode_seed = 0;               // dRandSetSeed before every evaluation.
  SimulationEngine engine = SimulationEngine::kFast;
  // Overlapping parts lock, never push (docs/model.md "Collisions"; kAllParts until model 3).
  PartContacts part_contacts = PartContacts::kOverlapsUnpushed;
  // Robust fitness: the mean over seeds ode_seed, ode_seed + 1, ... (this many times the cost).
  std::uint32_t solver_seeds = 1;
  TerrainConfig terrain;        // The paper's flat plane by default.
  Task task = Task::kDistance;  // Eq. (1) by default.

  bool operator==(const PhysicsConfig&) const = default;
};

// Returns what is wrong (naming the field), or nothing when every value is usable.
Status ValidatePhysics(const PhysicsConfig& config);

}  // namespace ribo
