// Activation function values.
#include "common/cppn/activation.h"

#include <cmath>

namespace ribo {
namespace {
constexpr double kSigmoidSlope = 4.9;  // NEAT's slope: near-linear over [-1, 1].
}  // namespace

double Activate(Activation activation, double x) {
  switch (activation) {
    case Activation::kIdentity:
      return x;
    case Activation::kSigmoid:
      return 1.0 / (1.0 + std::exp(-kSigmoidSlope * x));
    case Activation::kGaussian:
      return std::exp(-x * x);
    case Activation::kAbs:
      return std::fabs(x);
    case Activation::kCos:
      return std::cos(x);
    case Activation::kSin:
      return std::sin(x);
    case Activation::kBipolarSigmoid:
      return 2.0 / (1.0 + std::exp(-kSigmoidSlope * x)) - 1.0;
  }
  return x;
}

std::string_view ActivationName(Activation activation) {
  switch (activation) {
    case Activation::kIdentity:
      return "identity";
    case Activation::kSigmoid:
      return "sigmoid";
    case Activation::kGaussian:
      return "gaussian";
    case Activation::kAbs:
      return "abs";
    case Activation::kCos:
      return "cos";
    case Activation::kSin:
      return "sin";
    case Activation::kBipolarSigmoid:
      return "bipolar_sigmoid";
  }
  return "unknown";
}

}  // namespace ribo
