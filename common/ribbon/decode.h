// Ribbon decoding: the printer queries the CPPN at every position and turns its outputs into
// folds (paper, section 3.1; docs/model.md "CPPN query and folds").
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "common/cppn/network.h"
#include "common/ribbon/fold_pattern.h"
#include "common/ribbon/ribbon_config.h"
#include "common/sim/motor_drive.h"
#include "common/util/result.h"

namespace ribo {

// The ribbon CPPN's interface, in node id order within each kind: inputs x, d; outputs ud, lr,
// then m for a variable length, then phase and amplitude when the CPPN drives the motors
// (Controller::kCppnPhase).
inline constexpr std::size_t kRibbonInputs = 2;       // x, d.
inline constexpr std::size_t kFoldOutputs = 2;        // ud, lr.
inline constexpr std::size_t kMotorDriveOutputs = 2;  // phase, amplitude.
inline constexpr std::size_t kMaxRibbonOutputs = 5;   // ud, lr, m, phase, amplitude.
std::size_t RibbonOutputCount(const RibbonLayout& layout, Controller controller);

struct CppnInputs {
  double x;  // Signed position, (p - N/2) / (N/2), in [-1, 1).
  double d;  // Distance from the ribbon centre, |x|: the symmetric input.
};
CppnInputs InputsAt(std::uint32_t position, std::uint32_t segments);

// How the printer reads the CPPN: its outputs' sigmoid slope and what its bias node carries.
struct CppnReading {
  double output_slope = kNeatSigmoidSlope;  // FoldingConfig::output_sigmoid_slope.
  BiasInput bias = BiasInput::kConstant;    // FoldingConfig::bias_input.
};
CppnReading ReadingOf(const FoldingConfig& folding);

// Queries the network at `in` with the reading's bias value (1, or |x| = d).
void QueryAt(Network& network, const CppnInputs& in, const CppnReading& reading,
             std::span<double> outputs);

// The fold of the larger of |ud|, |lr| when it exceeds the threshold; a tie goes to lr, as the
// paper's rule reads ("if |ud| > |lr|" folds up or down). A non-finite output counts as 0.
Fold FoldFromOutputs(double ud, double lr, double threshold);

// The variable length chosen by output m in [-1, 1]: min + (m + 1) / 2 * (max - min), rounded
// to the nearest multiple of `motor_spacing` inside the range. A non-finite m picks the
// shortest length. REQUIRES: ValidateLayout passes for this range and spacing.
std::uint32_t LengthFromOutput(double m, const LengthRange& range, std::uint32_t motor_spacing);

// Checks that the network has the ribbon CPPN's inputs and outputs for this layout and
// controller, and that every output is a bipolar sigmoid (docs/model.md "CPPN"); the problem
// names the counts or the node gene.
Status CheckRibbonNetwork(const Network& network, const RibbonLayout& layout,
                          Controller controller);

// The length the CPPN chooses: the layout's fixed length, or for a variable layout its output
// m queried once at x = d = 0. REQUIRES: CheckRibbonNetwork passes for the layout.
std::uint32_t QueryRibbonLength(Network& network, const RibbonLayout& layout,
                                const CppnReading& reading);

// Queries the CPPN at every position p >= 1 of a ribbon of `segments` that is not a motor
// boundary, in order, calling at(p, ud, lr) with its fold outputs.
template <class At>
void QueryRibbonFolds(Network& network, const RibbonLayout& layout, std::uint32_t segments,
                      const CppnReading& reading, At&& at) {
  std::array<double, kMaxRibbonOutputs> out{};
  const std::span<double> outputs(out.data(), network.num_outputs());
  for (std::uint32_t p = 1; p < segments; ++p) {
    if (p % layout.motor_spacing == 0) continue;  // Control elements are never bent.
    QueryAt(network, InputsAt(p, segments), reading, outputs);
    at(p, out[0], out[1]);
  }
}

// Decodes the whole ribbon: its length (queried once at x = d = 0 for variable length), then a
// fold for every position p >= 1 that is not a motor boundary, read as `reading` says.
// REQUIRES: ValidateLayout(layout) and CheckRibbonNetwork pass.
FoldPattern DecodeRibbon(Network& network, const RibbonLayout& layout, double fold_threshold,
                         const CppnReading& reading = {});

// The drive of every motor of a ribbon of `segments` (Controller::kCppnPhase): the CPPN's last
// two outputs queried at motor j's boundary position (j + 1) * k, through DriveFromOutputs.
// REQUIRES: CheckRibbonNetwork(network, layout, Controller::kCppnPhase) passes.
std::vector<MotorDrive> QueryMotorDrives(Network& network, const RibbonLayout& layout,
                                         std::uint32_t segments, const CppnReading& reading);

}  // namespace ribo
