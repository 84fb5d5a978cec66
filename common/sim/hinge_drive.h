// The velocity a hinge motor is commanded before each step (docs/model.md "Actuation"): the
// sine as an angle target for the servo, or the sine as the velocity itself.
#pragma once

#include <cstdint>

#include "common/sim/motor_drive.h"
#include "common/sim/physics_config.h"

namespace ribo {

// Hinge velocity (rad/s, ODE's dParamVel) at `step` for a hinge at `angle_rad` (ODE's hinge
// angle, 0 as folded), with phase = w * step + drive.phase_rad:
//   Drive::kAngleTarget:  gain * (clamp(A sin(phase), +-s limit) - angle)
//   Drive::kVelocitySine: s A sin(phase)
// where s is drive.limit_scale. The motor's torque (dParamFMax) and the joint stops bound what
// the hinge does with it.
double HingeVelocity(const PhysicsConfig& physics, const MotorDrive& drive, std::uint32_t step,
                     double angle_rad);

}  // namespace ribo
