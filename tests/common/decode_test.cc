// Decoding CPPN outputs into folds and ribbon lengths (docs/model.md "CPPN query and folds").
#include "common/ribbon/decode.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "common/ribbon/seed_genome.h"

namespace ribo {
namespace {

TEST(Decode, InputsAreSignedPositionAndDistanceFromCentre) {
  EXPECT_DOUBLE_EQ(InputsAt(0, 60).x, -1.0);
  EXPECT_DOUBLE_EQ(InputsAt(30, 60).x, 0.0);
  EXPECT_DOUBLE_EQ(InputsAt(45, 60).x, 0.5);
  EXPECT_DOUBLE_EQ(InputsAt(15, 60).d, 0.5);
  EXPECT_DOUBLE_EQ(InputsAt(45, 60).d, 0.5);
}

TEST(Decode, ThresholdRule) {
  EXPECT_EQ(FoldFromOutputs(0.4, -0.4, 0.4), Fold::kNone);  // Must exceed, not reach.
  EXPECT_EQ(FoldFromOutputs(0.41, 0.1, 0.4), Fold::kUp);
  EXPECT_EQ(FoldFromOutputs(-0.9, 0.5, 0.4), Fold::kDown);
  EXPECT_EQ(FoldFromOutputs(0.5, 0.6, 0.4), Fold::kLeft);
  EXPECT_EQ(FoldFromOutputs(0.5, -0.6, 0.4), Fold::kRight);
  EXPECT_EQ(FoldFromOutputs(0.7, -0.7, 0.4), Fold::kRight);  // A tie goes to left/right.
  EXPECT_EQ(FoldFromOutputs(0.1, 0.2, 0.4), Fold::kNone);
}

TEST(Decode, NonFiniteOutputCountsAsZero) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(FoldFromOutputs(nan, 0.9, 0.4), Fold::kLeft);
  EXPECT_EQ(FoldFromOutputs(-0.9, nan, 0.4), Fold::kDown);
  EXPECT_EQ(FoldFromOutputs(nan, nan, 0.4), Fold::kNone);
}

TEST(Decode, VariableLengthMapsOutputOntoTheRangeInMultiplesOfK) {
  const LengthRange range{60, 300};
  EXPECT_EQ(LengthFromOutput(-1.0, range, 30), 60u);
  EXPECT_EQ(LengthFromOutput(1.0, range, 30), 300u);
  EXPECT_EQ(LengthFromOutput(0.0, range, 30), 180u);
  EXPECT_EQ(LengthFromOutput(-0.99, range, 15), 60u);  // 61.2 rounds to 60.
  EXPECT_EQ(LengthFromOutput(-0.9, range, 10), 70u);   // 72 rounds to 70.
  EXPECT_EQ(LengthFromOutput(std::numeric_limits<double>::quiet_NaN(), range, 30), 60u);
  EXPECT_EQ(LengthFromOutput(-1.0, LengthRange{50, 100}, 30), 60u);  // Stays inside the range.
}

TEST(Decode, SeedWithZeroWeightsPrintsAStraightRibbon) {
  Result<Network> net = Network::Compile(RibbonSeedGenome(false, 0.0));
  ASSERT_TRUE(net.ok()) << net.error();
  const FoldPattern pattern = DecodeRibbon(net.value(), RibbonLayout{}, 0.4);
  EXPECT_EQ(FormatFoldPattern(pattern), std::string(60, '.'));
}

TEST(Decode, StrongBiasFoldsEveryPositionExceptTheBoundaries) {
  Genome genome = RibbonSeedGenome(false, 0.0);
  genome.connections[1].weight = 1.0;  // bias -> ud: ud = bipolar(1) = 0.985 everywhere.
  Result<Network> net = Network::Compile(genome);
  ASSERT_TRUE(net.ok()) << net.error();
  RibbonLayout layout;
  layout.segments = 30;
  layout.motor_spacing = 10;
  EXPECT_EQ(FormatFoldPattern(DecodeRibbon(net.value(), layout, 0.4)),
            ".UUUUUUUUU.UUUUUUUUU.UUUUUUUUU");
}

TEST(Decode, OutputSlopeDecidesWhetherAWeakOutputFolds) {
  Genome genome = RibbonSeedGenome(false, 0.0);
  genome.connections[1].weight = 0.1;  // bias -> ud: ud = 2 / (1 + e^(-0.1 s)) - 1.
  Result<Network> net = Network::Compile(genome);
  ASSERT_TRUE(net.ok()) << net.error();
  RibbonLayout layout;
  layout.segments = 30;
  layout.motor_spacing = 10;
  // s = 4.9: ud = 0.240, under the threshold; s = 10: ud = 0.462, over it.
  ASSERT_LT(2.0 / (1.0 + std::exp(-0.49)) - 1.0, 0.4);
  ASSERT_GT(2.0 / (1.0 + std::exp(-1.0)) - 1.0, 0.4);
  EXPECT_EQ(FormatFoldPattern(DecodeRibbon(net.value(), layout, 0.4)), std::string(30, '.'));
  EXPECT_EQ(FormatFoldPattern(DecodeRibbon(net.value(), layout, 0.4, CppnReading{4.9})),
            std::string(30, '.'));
  EXPECT_EQ(FormatFoldPattern(DecodeRibbon(net.value(), layout, 0.4, CppnReading{10.0})),
            ".UUUUUUUUU.UUUUUUUUU.UUUUUUUUU");
}

TEST(Decode, DistanceInputMakesSymmetricPatterns) {
  Genome genome = RibbonSeedGenome(false, 0.0);
  genome.connections[2].weight = 2.0;   // d -> lr
  genome.connections[3].weight = -1.0;  // bias -> lr: lr = bipolar(2d - 1).
  Result<Network> net = Network::Compile(genome);
  ASSERT_TRUE(net.ok()) << net.error();
  RibbonLayout layout;
  layout.segments = 60;
  layout.motor_spacing = 60;
  const std::string text = FormatFoldPattern(DecodeRibbon(net.value(), layout, 0.4));
  // Position p and 60 - p have the same d, so the same fold.
  for (int p = 1; p < 60; ++p) EXPECT_EQ(text[p], text[60 - p]) << "position " << p;
  EXPECT_EQ(text[1], 'L');   // d near 1.
  EXPECT_EQ(text[30], 'R');  // d = 0.
}

TEST(Decode, VariableLengthQueriesOutputM) {
  Genome genome = RibbonSeedGenome(true, 0.0);
  genome.connections[5].weight = 10.0;  // bias -> m: m ~ 1, the longest ribbon.
  Result<Network> net = Network::Compile(genome);
  ASSERT_TRUE(net.ok()) << net.error();
  RibbonLayout layout;
  layout.variable = LengthRange{60, 300};
  layout.motor_spacing = 15;
  ASSERT_TRUE(CheckRibbonNetwork(*net, layout, Controller::kAntiphase).ok());
  EXPECT_EQ(DecodeRibbon(net.value(), layout, 0.4).size(), 300u);
}

TEST(Decode, OutputsMustBeBipolarSigmoids) {
  for (const bool variable : {false, true}) {
    Genome genome = RibbonSeedGenome(variable, 0.0);
    RibbonLayout layout;
    if (variable) layout.variable = LengthRange{};
    Result<Network> seed = Network::Compile(genome);
    ASSERT_TRUE(seed.ok()) << seed.error();
    EXPECT_TRUE(CheckRibbonNetwork(*seed, layout, Controller::kAntiphase).ok());
    genome.nodes.back().activation = Activation::kSigmoid;  // The last output: lr or m.
    Result<Network> net = Network::Compile(genome);
    ASSERT_TRUE(net.ok()) << net.error();
    EXPECT_EQ(CheckRibbonNetwork(*net, layout, Controller::kAntiphase).error(),
              variable
                  ? "node gene 5 (output m) has activation SIGMOID; outputs use BIPOLAR_SIGMOID"
                  : "node gene 4 (output lr) has activation SIGMOID; outputs use "
                    "BIPOLAR_SIGMOID");
  }
  Genome genome = RibbonSeedGenome(false, 0.0);
  genome.nodes[3].activation = Activation::kIdentity;  // ud.
  Result<Network> net = Network::Compile(genome);
  ASSERT_TRUE(net.ok()) << net.error();
  EXPECT_EQ(CheckRibbonNetwork(*net, RibbonLayout{}, Controller::kAntiphase).error(),
            "node gene 3 (output ud) has activation IDENTITY; outputs use BIPOLAR_SIGMOID");
}

TEST(Decode, NetworkMustMatchTheLayout) {
  Result<Network> fixed = Network::Compile(RibbonSeedGenome(false, 0.0));
  ASSERT_TRUE(fixed.ok());
  RibbonLayout variable;
  variable.variable = LengthRange{};
  EXPECT_FALSE(CheckRibbonNetwork(*fixed, variable, Controller::kAntiphase).ok());
  EXPECT_TRUE(CheckRibbonNetwork(*fixed, RibbonLayout{}, Controller::kAntiphase).ok());
}

TEST(Decode, TheCoEvolvedControllerAddsPhaseAndAmplitudeOutputs) {
  for (const bool variable : {false, true}) {
    RibbonLayout layout;
    if (variable) layout.variable = LengthRange{};
    const Genome paper = RibbonSeedGenome(variable, 0.5);
    const Genome drives = RibbonSeedGenome(variable, 0.5, Controller::kCppnPhase);
    EXPECT_EQ(RibbonOutputCount(layout, Controller::kCppnPhase), variable ? 5u : 4u);
    // The paper's seed is a prefix: same nodes and innovations, two outputs more.
    ASSERT_EQ(drives.nodes.size(), paper.nodes.size() + 2);
    EXPECT_EQ(drives.nodes.back().id, paper.nodes.back().id + 2);
    for (std::size_t i = 0; i < paper.connections.size(); ++i)
      EXPECT_EQ(drives.connections[i].innovation, paper.connections[i].innovation);
    Result<Network> paper_net = Network::Compile(paper);
    Result<Network> drive_net = Network::Compile(drives);
    ASSERT_TRUE(paper_net.ok() && drive_net.ok());
    EXPECT_TRUE(CheckRibbonNetwork(*drive_net, layout, Controller::kCppnPhase).ok());
    EXPECT_EQ(CheckRibbonNetwork(*paper_net, layout, Controller::kCppnPhase).error(),
              variable ? "the ribbon CPPN needs 2 inputs (x, d) and 5 outputs (ud, lr, m, phase, "
                         "amplitude); the genome has 2 inputs and 3 outputs"
                       : "the ribbon CPPN needs 2 inputs (x, d) and 4 outputs (ud, lr, phase, "
                         "amplitude); the genome has 2 inputs and 2 outputs");
    EXPECT_FALSE(CheckRibbonNetwork(*drive_net, layout, Controller::kAntiphase).ok());
    // The folds read the same outputs either way.
    EXPECT_EQ(DecodeRibbon(drive_net.value(), layout, 0.4),
              DecodeRibbon(paper_net.value(), layout, 0.4));
  }
}

TEST(Decode, MotorDrivesAreQueriedAtEachBoundary) {
  // phase <- x with a steep weight, amplitude <- bias: at boundary p the phase output is
  // BipolarSigmoid(w * x(p)) and the amplitude BipolarSigmoid(b).
  Genome genome = RibbonSeedGenome(false, 0.0, Controller::kCppnPhase);
  constexpr std::uint32_t kPhase = 5;
  constexpr std::uint32_t kAmplitude = 6;
  genome.connections.push_back({100, kNodeX, kPhase, 0.3, true});
  for (ConnectionGene& c : genome.connections) {
    if (c.to == kAmplitude && c.from == kNodeBias) c.weight = -0.2;
  }
  Result<Network> net = Network::Compile(genome);
  ASSERT_TRUE(net.ok()) << net.error();
  RibbonLayout layout;
  layout.segments = 60;
  layout.motor_spacing = 15;
  const std::vector<MotorDrive> drives = QueryMotorDrives(net.value(), layout, 60, CppnReading{});
  ASSERT_EQ(drives.size(), 3u);
  const auto bipolar = [](double x) { return 2.0 / (1.0 + std::exp(-4.9 * x)) - 1.0; };
  for (std::uint32_t j = 0; j < 3; ++j) {
    const double x = InputsAt((j + 1) * 15, 60).x;
    const MotorDrive expected = DriveFromOutputs(bipolar(0.3 * x), bipolar(-0.2));
    EXPECT_NEAR(drives[j].phase_rad, expected.phase_rad, 1e-12) << j;
    EXPECT_NEAR(drives[j].limit_scale, expected.limit_scale, 1e-12) << j;
  }
  // Motor 1 sits at the ribbon's centre, x = 0: phase output 0, phase pi.
  EXPECT_NEAR(drives[1].phase_rad, std::numbers::pi, 1e-12);
}

TEST(Decode, TheAbsPositionBiasCarriesTheDistanceInput) {
  // Bias -> ud with weight w read as |x| folds as d -> ud with weight w read with the constant
  // bias (whose links then weigh 0); with the constant bias it folds everywhere alike.
  constexpr double kWeight = 0.6;
  const auto weighted = [](std::uint32_t from) {
    Genome genome = RibbonSeedGenome(false, 0.0);
    for (ConnectionGene& c : genome.connections) {
      if (c.from == from && c.to == kNodeUpDown) c.weight = kWeight;
    }
    return genome;
  };
  Result<Network> from_bias = Network::Compile(weighted(kNodeBias));
  Result<Network> from_d = Network::Compile(weighted(kNodeD));
  ASSERT_TRUE(from_bias.ok() && from_d.ok());
  RibbonLayout layout;
  layout.segments = 60;
  layout.motor_spacing = 10;
  const CppnReading abs_position{kNeatSigmoidSlope, BiasInput::kAbsPosition};
  const FoldPattern read_abs = DecodeRibbon(from_bias.value(), layout, 0.4, abs_position);
  EXPECT_EQ(read_abs, DecodeRibbon(from_d.value(), layout, 0.4));
  // Near the centre |x| is small, so fewer positions fold than with a constant 1.
  const std::string constant = FormatFoldPattern(DecodeRibbon(from_bias.value(), layout, 0.4));
  const std::string abs = FormatFoldPattern(read_abs);
  EXPECT_EQ(std::count(constant.begin(), constant.end(), 'U'), 54);
  EXPECT_LT(std::count(abs.begin(), abs.end(), 'U'), 54);
  EXPECT_GT(std::count(abs.begin(), abs.end(), 'U'), 0);
  EXPECT_EQ(abs[30 - 1], '.');  // |x| = 1/30 beside the centre.
  EXPECT_EQ(abs[1], 'U');       // |x| = 29/30 near the end.
}

TEST(MotorDrive, OutputsMapOntoPhaseAndLimitScale) {
  EXPECT_DOUBLE_EQ(DriveFromOutputs(-1, -1).phase_rad, 0.0);
  EXPECT_DOUBLE_EQ(DriveFromOutputs(-1, -1).limit_scale, 0.0);
  EXPECT_DOUBLE_EQ(DriveFromOutputs(0, 0).phase_rad, std::numbers::pi);
  EXPECT_DOUBLE_EQ(DriveFromOutputs(0, 0).limit_scale, 0.5);
  EXPECT_DOUBLE_EQ(DriveFromOutputs(1, 1).phase_rad, 0.0);  // 2 pi wraps to 0.
  EXPECT_DOUBLE_EQ(DriveFromOutputs(1, 1).limit_scale, 1.0);
  EXPECT_DOUBLE_EQ(DriveFromOutputs(0.5, 0.5).phase_rad, 1.5 * std::numbers::pi);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(DriveFromOutputs(nan, nan), DriveFromOutputs(0, 0));
  for (int i = -20; i <= 20; ++i) {
    const MotorDrive d = DriveFromOutputs(i / 20.0, i / 20.0);
    EXPECT_GE(d.phase_rad, 0.0);
    EXPECT_LT(d.phase_rad, 2 * std::numbers::pi);
  }
}

TEST(MotorDrive, AntiphaseIsThePapersGait) {
  const std::vector<MotorDrive> drives = AntiphaseDrives(4, std::numbers::pi);
  ASSERT_EQ(drives.size(), 4u);
  for (std::uint32_t j = 0; j < 4; ++j) {
    EXPECT_EQ(drives[j].phase_rad, j * std::numbers::pi);
    EXPECT_EQ(drives[j].limit_scale, 1.0);
  }
}

}  // namespace
}  // namespace ribo
