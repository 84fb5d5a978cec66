// The paper's drives and the CPPN's.
#include "common/sim/motor_drive.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ribo {

std::vector<MotorDrive> AntiphaseDrives(std::uint32_t motors, double phase_offset_rad) {
  std::vector<MotorDrive> drives(motors);
  // j * offset exactly as the simulation has always formed it, so the paper's gait is unchanged
  // bit for bit.
  for (std::uint32_t j = 0; j < motors; ++j) drives[j].phase_rad = j * phase_offset_rad;
  return drives;
}

MotorDrive DriveFromOutputs(double phase_output, double amplitude_output) {
  const auto usable = [](double v) { return std::isfinite(v) ? std::clamp(v, -1.0, 1.0) : 0.0; };
  constexpr double kTurn = 2.0 * std::numbers::pi;
  double phase = std::numbers::pi * (usable(phase_output) + 1.0);
  if (phase >= kTurn) phase -= kTurn;  // An output of exactly 1 is the same phase as -1.
  return MotorDrive{phase, (usable(amplitude_output) + 1.0) / 2.0};
}

}  // namespace ribo
