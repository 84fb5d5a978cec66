// The activation functions of a CPPN node.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace ribo {

enum class Activation : std::uint8_t {
  kIdentity,        // x; input and bias nodes.
  kSigmoid,         // 1 / (1 + e^(-4.9 x)), NEAT's steepened sigmoid.
  kGaussian,        // e^(-x^2): symmetric.
  kAbs,             // |x|: symmetric.
  kCos,             // cos(x): periodic and symmetric.
  kSin,             // sin(x): periodic.
  kBipolarSigmoid,  // 2 / (1 + e^(-4.9 x)) - 1, in (-1, 1): the CPPN outputs.
};

// The functions a new hidden node draws from, with equal probability (paper, section 4.2).
inline constexpr std::array<Activation, 5> kHiddenActivations = {
    Activation::kSigmoid, Activation::kGaussian, Activation::kAbs, Activation::kCos,
    Activation::kSin};

double Activate(Activation activation, double x);
std::string_view ActivationName(Activation activation);

}  // namespace ribo
