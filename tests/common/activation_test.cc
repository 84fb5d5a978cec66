// Values of the CPPN activation functions.
#include "common/cppn/activation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ribo {
namespace {

TEST(Activation, SigmoidIsSteepenedLogistic) {
  EXPECT_DOUBLE_EQ(Activate(Activation::kSigmoid, 0.0), 0.5);
  EXPECT_DOUBLE_EQ(Activate(Activation::kSigmoid, 1.0), 1.0 / (1.0 + std::exp(-4.9)));
  EXPECT_NEAR(Activate(Activation::kSigmoid, -10.0), 0.0, 1e-20);
}

TEST(Activation, BipolarSigmoidIsOddAndBoundedByOne) {
  EXPECT_DOUBLE_EQ(Activate(Activation::kBipolarSigmoid, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(Activate(Activation::kBipolarSigmoid, 0.3),
                   -Activate(Activation::kBipolarSigmoid, -0.3));
  EXPECT_DOUBLE_EQ(Activate(Activation::kBipolarSigmoid, 0.5), 2.0 / (1.0 + std::exp(-2.45)) - 1.0);
  EXPECT_LT(Activate(Activation::kBipolarSigmoid, 100.0), 1.0 + 1e-15);
}

TEST(Activation, SlopeSteepensBothSigmoids) {
  EXPECT_DOUBLE_EQ(Activate(Activation::kBipolarSigmoid, 0.5, 2.0),
                   2.0 / (1.0 + std::exp(-1.0)) - 1.0);
  EXPECT_DOUBLE_EQ(Activate(Activation::kSigmoid, 0.5, 2.0), 1.0 / (1.0 + std::exp(-1.0)));
  // The default is NEAT's slope, bit for bit.
  EXPECT_EQ(Activate(Activation::kBipolarSigmoid, 0.37),
            Activate(Activation::kBipolarSigmoid, 0.37, 4.9));
  EXPECT_EQ(Activate(Activation::kGaussian, 0.5, 2.0), Activate(Activation::kGaussian, 0.5));
}

TEST(Activation, SymmetricAndPeriodicFunctions) {
  EXPECT_DOUBLE_EQ(Activate(Activation::kGaussian, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(Activate(Activation::kGaussian, 1.0), std::exp(-1.0));
  EXPECT_DOUBLE_EQ(Activate(Activation::kGaussian, -1.5), Activate(Activation::kGaussian, 1.5));
  EXPECT_DOUBLE_EQ(Activate(Activation::kAbs, -2.5), 2.5);
  EXPECT_DOUBLE_EQ(Activate(Activation::kCos, std::numbers::pi), -1.0);
  EXPECT_DOUBLE_EQ(Activate(Activation::kSin, std::numbers::pi / 2), 1.0);
  EXPECT_DOUBLE_EQ(Activate(Activation::kIdentity, -3.25), -3.25);
}

TEST(Activation, HiddenNodesDrawFromTheFivePaperFunctions) {
  EXPECT_EQ(kHiddenActivations.size(), 5u);
  for (Activation a : kHiddenActivations) {
    EXPECT_NE(a, Activation::kIdentity);
    EXPECT_NE(a, Activation::kBipolarSigmoid);
  }
}

}  // namespace
}  // namespace ribo
