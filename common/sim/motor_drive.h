// How each hinge motor is driven (docs/model.md "Actuation"): the phase of its sine and how much
// of the target limit it may use. The paper's gait gives hinge j the phase j * pi and the whole
// limit; the co-evolved controller (the paper's future work) reads both from the ribbon CPPN.
#pragma once

#include <cstdint>
#include <vector>

namespace ribo {

enum class Controller : std::uint8_t {
  // The paper: hinge j's target is clamp(amplitude * sin(w t + j * phase_offset), +-limit).
  kAntiphase,
  // The ribbon CPPN has two more outputs, queried at each motor's boundary: hinge j's phase
  // phi_j in [0, 2 pi) and limit scale s_j in [0, 1]; the target is
  // clamp(amplitude * sin(w t + phi_j), +-s_j * limit).
  kCppnPhase,
};

struct MotorDrive {
  double phase_rad = 0.0;    // Added to w t.
  double limit_scale = 1.0;  // Of target_limit_deg.

  bool operator==(const MotorDrive&) const = default;
};

// The paper's drives: phase j * phase_offset_rad, the whole limit.
std::vector<MotorDrive> AntiphaseDrives(std::uint32_t motors, double phase_offset_rad);

// One motor's drive from the CPPN's phase and amplitude outputs, each in [-1, 1]: phase
// pi * (phase_output + 1) wrapped into [0, 2 pi), scale (amplitude_output + 1) / 2. A
// non-finite output counts as 0, as the fold outputs do.
MotorDrive DriveFromOutputs(double phase_output, double amplitude_output);

}  // namespace ribo
