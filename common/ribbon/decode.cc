// CPPN outputs to folds and ribbon lengths.
#include "common/ribbon/decode.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace ribo {

static_assert(FoldingConfig{}.output_sigmoid_slope == kNeatSigmoidSlope,
              "DecodeRibbon's default slope is the configuration's default");

CppnInputs InputsAt(std::uint32_t position, std::uint32_t segments) {
  const double half = static_cast<double>(segments) / 2.0;
  const double x = (static_cast<double>(position) - half) / half;
  return {x, std::fabs(x)};
}

CppnReading ReadingOf(const FoldingConfig& folding) {
  return CppnReading{folding.output_sigmoid_slope, folding.bias_input};
}

void QueryAt(Network& network, const CppnInputs& in, const CppnReading& reading,
             std::span<double> outputs) {
  const std::array<double, kRibbonInputs> inputs{in.x, in.d};
  const double bias = reading.bias == BiasInput::kAbsPosition ? in.d : 1.0;
  network.Activate(inputs, outputs, reading.output_slope, bias);
}

Fold FoldFromOutputs(double ud, double lr, double threshold) {
  if (!std::isfinite(ud)) ud = 0.0;
  if (!std::isfinite(lr)) lr = 0.0;
  const double a_ud = std::fabs(ud);
  const double a_lr = std::fabs(lr);
  if (a_ud > a_lr) return a_ud > threshold ? (ud > 0 ? Fold::kUp : Fold::kDown) : Fold::kNone;
  return a_lr > threshold ? (lr > 0 ? Fold::kLeft : Fold::kRight) : Fold::kNone;
}

std::uint32_t LengthFromOutput(double m, const LengthRange& range, std::uint32_t motor_spacing) {
  const std::uint32_t k = motor_spacing;
  const std::uint32_t lowest = (range.min_segments + k - 1) / k * k;
  const std::uint32_t highest = range.max_segments / k * k;
  if (!std::isfinite(m)) return lowest;
  const double wanted = range.min_segments + (std::clamp(m, -1.0, 1.0) + 1.0) / 2.0 *
                                                 (range.max_segments - range.min_segments);
  const auto rounded = static_cast<std::uint32_t>(std::lround(wanted / k)) * k;
  return std::clamp(rounded, lowest, highest);
}

std::size_t RibbonOutputCount(const RibbonLayout& layout, Controller controller) {
  return kFoldOutputs + (layout.variable ? 1 : 0) +
         (controller == Controller::kCppnPhase ? kMotorDriveOutputs : 0);
}

Status CheckRibbonNetwork(const Network& network, const RibbonLayout& layout,
                          Controller controller) {
  std::vector<const char*> names = {"ud", "lr"};
  if (layout.variable) names.push_back("m");
  if (controller == Controller::kCppnPhase) names.insert(names.end(), {"phase", "amplitude"});
  const std::size_t outputs = names.size();
  if (network.num_inputs() != kRibbonInputs || network.num_outputs() != outputs) {
    std::string listed;
    for (const char* name : names) listed += std::string(listed.empty() ? "" : ", ") + name;
    return Error{"the ribbon CPPN needs " + std::to_string(kRibbonInputs) + " inputs (x, d) and " +
                 std::to_string(outputs) + " outputs (" + listed + ")" + "; the genome has " +
                 std::to_string(network.num_inputs()) + " inputs and " +
                 std::to_string(network.num_outputs()) + " outputs"};
  }
  for (std::size_t i = 0; i < outputs; ++i) {
    const NodeGene& node = network.output_nodes()[i];
    if (node.activation == Activation::kBipolarSigmoid) continue;
    return Error{"node gene " + std::to_string(node.id) + " (output " + names[i] +
                 ") has activation " + std::string(ActivationName(node.activation)) +
                 "; outputs use " + std::string(ActivationName(Activation::kBipolarSigmoid))};
  }
  return Status::Ok();
}

std::uint32_t QueryRibbonLength(Network& network, const RibbonLayout& layout,
                                const CppnReading& reading) {
  if (!layout.variable) return layout.segments;
  std::array<double, kMaxRibbonOutputs> out{};
  const std::span<double> outputs(out.data(), network.num_outputs());
  QueryAt(network, CppnInputs{0.0, 0.0}, reading, outputs);
  return LengthFromOutput(out[2], *layout.variable, layout.motor_spacing);
}

FoldPattern DecodeRibbon(Network& network, const RibbonLayout& layout, double fold_threshold,
                         const CppnReading& reading) {
  const std::uint32_t segments = QueryRibbonLength(network, layout, reading);
  FoldPattern pattern(segments, Fold::kNone);
  QueryRibbonFolds(network, layout, segments, reading, [&](std::uint32_t p, double ud, double lr) {
    pattern[p] = FoldFromOutputs(ud, lr, fold_threshold);
  });
  return pattern;
}

std::vector<MotorDrive> QueryMotorDrives(Network& network, const RibbonLayout& layout,
                                         std::uint32_t segments, const CppnReading& reading) {
  const std::uint32_t k = layout.motor_spacing;
  const std::uint32_t motors = MotorCount(segments, k);
  std::array<double, kMaxRibbonOutputs> out{};
  const std::span<double> outputs(out.data(), network.num_outputs());
  const std::size_t phase = network.num_outputs() - kMotorDriveOutputs;
  std::vector<MotorDrive> drives;
  drives.reserve(motors);
  for (std::uint32_t j = 0; j < motors; ++j) {
    QueryAt(network, InputsAt((j + 1) * k, segments), reading, outputs);
    drives.push_back(DriveFromOutputs(out[phase], out[phase + 1]));
  }
  return drives;
}

}  // namespace ribo
