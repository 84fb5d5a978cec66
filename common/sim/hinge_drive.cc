// The two readings of the paper's "5 sin(t)" as a motor command.
#include "common/sim/hinge_drive.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ribo {

double HingeVelocity(const PhysicsConfig& physics, const MotorDrive& drive, std::uint32_t step,
                     double angle_rad) {
  const double phase = physics.angular_frequency_rad_per_step * step + drive.phase_rad;
  if (physics.drive == Drive::kVelocitySine) {
    return drive.limit_scale * physics.amplitude_rad * std::sin(phase);
  }
  const double bound = drive.limit_scale * (physics.target_limit_deg * std::numbers::pi / 180.0);
  const double target = std::clamp(physics.amplitude_rad * std::sin(phase), -bound, bound);
  return physics.servo_gain_per_s * (target - angle_rad);
}

}  // namespace ribo
