// Activation function values.
#include "common/cppn/activation.h"

#include <cmath>

namespace ribo {

double Activate(Activation activation, double x, double slope) {
  switch (activation) {
    case Activation::kIdentity:
      return x;
    case Activation::kSigmoid:
      return 1.0 / (1.0 + std::exp(-slope * x));
    case Activation::kGaussian:
      return std::exp(-x * x);
    case Activation::kAbs:
      return std::fabs(x);
    case Activation::kCos:
      return std::cos(x);
    case Activation::kSin:
      return std::sin(x);
    case Activation::kBipolarSigmoid:
      return 2.0 / (1.0 + std::exp(-slope * x)) - 1.0;
  }
  return x;
}

std::string_view ActivationName(Activation activation) {
  switch (activation) {
    case Activation::kIdentity:
      return "IDENTITY";
    case Activation::kSigmoid:
      return "SIGMOID";
    case Activation::kGaussian:
      return "GAUSSIAN";
    case Activation::kAbs:
      return "ABS";
    case Activation::kCos:
      return "COS";
    case Activation::kSin:
      return "SIN";
    case Activation::kBipolarSigmoid:
      return "BIPOLAR_SIGMOID";
  }
  return "unknown";
}

}  // namespace ribo
