// The activation functions of a CPPN node.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace ribo {

enum class Activation : std::uint8_t {
  kIdentity,        // x; input and bias nodes.
  kSigmoid,         // 1 / (1 + e^(-s x)), NEAT's steepened sigmoid.
  kGaussian,        // e^(-x^2): symmetric.
  kAbs,             // |x|: symmetric.
  kCos,             // cos(x): periodic and symmetric.
  kSin,             // sin(x): periodic.
  kBipolarSigmoid,  // 2 / (1 + e^(-s x)) - 1, in (-1, 1): the CPPN outputs.
};

// NEAT's sigmoid slope s, near-linear over [-1, 1]. Hidden nodes always use it; the slope of
// the outputs is a setting of the network's user (FoldingConfig::output_sigmoid_slope for the
// ribbon CPPN), and this is its default.
inline constexpr double kNeatSigmoidSlope = 4.9;

// The functions a new hidden node draws from, with equal probability (paper, section 4.2).
inline constexpr std::array<Activation, 5> kHiddenActivations = {
    Activation::kSigmoid, Activation::kGaussian, Activation::kAbs, Activation::kCos,
    Activation::kSin};

// `activation` of `x`; `slope` is the s of the two sigmoids, which the other functions ignore.
double Activate(Activation activation, double x, double slope = kNeatSigmoidSlope);
// The schema's name of the function: "SIGMOID", "BIPOLAR_SIGMOID", ...
std::string_view ActivationName(Activation activation);

}  // namespace ribo
