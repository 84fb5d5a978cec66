// The hinge motor's commanded velocity against the formulas of docs/model.md "Actuation".
#include "common/sim/hinge_drive.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ribo {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(HingeDrive, TheAngleTargetIsTheClampedSineThroughTheServo) {
  const PhysicsConfig physics;  // 5 sin(0.03 step), +-45 degrees, gain 9.
  const MotorDrive drive{kPi, 1.0};
  for (std::uint32_t step : {0u, 3u, 10u, 52u, 100u, 157u, 1499u}) {
    for (double angle : {-0.5, 0.0, 0.2}) {
      const double sine = 5.0 * std::sin(0.03 * step + kPi);
      const double target = std::clamp(sine, -kPi / 4, kPi / 4);
      EXPECT_DOUBLE_EQ(HingeVelocity(physics, drive, step, angle), 9.0 * (target - angle))
          << "step " << step << ", angle " << angle;
    }
  }
  // The limit scale narrows the clamp: half the limit at the crest.
  const MotorDrive half{0.0, 0.5};
  EXPECT_DOUBLE_EQ(HingeVelocity(physics, half, 52, 0.0), 9.0 * kPi / 8);
}

TEST(HingeDrive, TheVelocitySineIsTheVelocityItselfWhateverTheAngle) {
  PhysicsConfig physics;
  physics.drive = Drive::kVelocitySine;
  for (std::uint32_t step : {0u, 7u, 52u, 105u, 900u}) {
    const double expected = 5.0 * std::sin(0.03 * step + 0.5);
    for (double angle : {-0.7, 0.0, 0.7}) {
      EXPECT_DOUBLE_EQ(HingeVelocity(physics, MotorDrive{0.5, 1.0}, step, angle), expected);
    }
    EXPECT_DOUBLE_EQ(HingeVelocity(physics, MotorDrive{0.5, 0.25}, step, 0.0), 0.25 * expected);
  }
  // Neither the target limit nor the servo gain enters.
  PhysicsConfig other = physics;
  other.target_limit_deg = 1.0;
  other.servo_gain_per_s = 100.0;
  EXPECT_EQ(HingeVelocity(other, MotorDrive{}, 40, 0.3),
            HingeVelocity(physics, MotorDrive{}, 40, 0.3));
}

}  // namespace
}  // namespace ribo
