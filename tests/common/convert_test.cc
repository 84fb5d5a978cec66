// Schema messages <-> structs, and the schema defaults matching the structs' (docs/model.md).
#include "common/proto/convert.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/proto/genome_wire.h"
#include "common/proto/message_io.h"
#include "common/ribbon/seed_genome.h"
#include "common/util/rng.h"
#include "tests/support/schema_walk.h"

namespace ribo {

namespace pb = ::ribo::v1;
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::Not;

TEST(Convert, GenomeRoundTrips) {
  Genome genome = RibbonSeedGenome(true, 0.5);
  genome.id = 17;
  genome.nodes.push_back({9, NodeKind::kHidden, Activation::kGaussian});
  genome.connections.push_back({77, 1, 9, -1.25, false});
  Result<Genome> back = GenomeFromProto(GenomeToProto(genome));
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(*back, genome);
}

TEST(Convert, GenomeWireBytesAreTheSerializersBytes) {
  // Random genomes, large ids and innovations, negative and non-integral weights, every
  // activation and kind: the bytes must equal what the generated code writes.
  Rng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    Genome genome = RibbonSeedGenome(trial % 2 == 0, rng.Uniform(-3, 3));
    genome.id = rng.NextU64() >> (trial % 64);
    for (int h = 0; h < trial % 7; ++h) {
      const auto id = static_cast<std::uint32_t>(6 + rng.Below(1u << (h * 4)));
      genome.nodes.push_back(
          {id, NodeKind::kHidden, kHiddenActivations[rng.Below(kHiddenActivations.size())]});
      genome.connections.push_back(
          {rng.NextU64() >> rng.Below(64), 0, id, rng.Normal() * 1e3, rng.Chance(0.5)});
    }
    pb::EvaluationJob job;
    job.mutable_key()->set_run(3);
    GenomeToProto(genome, job.mutable_genome());
    pb::EvaluationJob key_only;
    key_only.mutable_key()->set_run(3);
    std::string bytes = key_only.SerializeAsString();
    AppendGenomeField(pb::EvaluationJob::kGenomeFieldNumber, genome, &bytes);
    ASSERT_EQ(bytes, job.SerializeAsString()) << "trial " << trial;
  }
}

TEST(Convert, HiddenNodeWithoutActivationIsRejected) {
  pb::Genome message = GenomeToProto(RibbonSeedGenome(false, 0));
  pb::NodeGene* node = message.add_nodes();
  node->set_id(8);
  node->set_kind(pb::HIDDEN);
  EXPECT_THAT(GenomeFromProto(message).error(),
              HasSubstr("node gene 8: activation is unspecified"));
}

TEST(Convert, SchemaDefaultsAreTheStructDefaults) {
  Result<FoldingConfig> folding = FoldingFromProto(pb::SimulationSpec());
  ASSERT_TRUE(folding.ok()) << folding.error();
  EXPECT_EQ(*folding, FoldingConfig{});
  Result<RibbonLayout> layout = LayoutFromProto(pb::RibbonSpec());
  ASSERT_TRUE(layout.ok()) << layout.error();
  EXPECT_EQ(*layout, RibbonLayout{});
}

TEST(Convert, FoldingFieldsAreReadAndValidated) {
  pb::SimulationSpec spec;
  spec.set_fold_threshold(0.25);
  spec.set_output_sigmoid_slope(2.5);
  Result<FoldingConfig> folding = FoldingFromProto(spec);
  ASSERT_TRUE(folding.ok()) << folding.error();
  EXPECT_EQ(folding->fold_threshold, 0.25);
  EXPECT_EQ(folding->output_sigmoid_slope, 2.5);
  spec.set_output_sigmoid_slope(0.0);
  EXPECT_EQ(FoldingFromProto(spec).error(), "simulation.output_sigmoid_slope must be > 0");
}

TEST(Convert, LayoutRoundTripsAndIsValidated) {
  RibbonLayout layout;
  layout.variable = LengthRange{60, 300};
  layout.motor_spacing = 15;
  layout.collisions = CollisionMode::kOff;
  Result<RibbonLayout> back = LayoutFromProto(LayoutToProto(layout));
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(*back, layout);

  pb::RibbonSpec bad;
  bad.set_segments(100);
  bad.set_motor_spacing(30);
  EXPECT_THAT(LayoutFromProto(bad).error(), HasSubstr("ribbon.segments 100"));
}

// Every field of the simulation spec, set off its default by walking the descriptor, survives
// the conversion to structs and back: a field added to the schema but not to a conversion fails.
TEST(Convert, EverySimulationFieldRoundTrips) {
  pb::SimulationSpec spec;
  testing::SetUnsetFieldsOffDefault(&spec);
  ASSERT_THAT(testing::FieldsAtDefault(spec), IsEmpty());
  Result<FoldingConfig> folding = FoldingFromProto(spec);
  ASSERT_TRUE(folding.ok()) << folding.error();
  Result<PhysicsConfig> physics = PhysicsFromProto(spec);
  ASSERT_TRUE(physics.ok()) << physics.error();
  pb::SimulationSpec back;
  FoldingToProto(*folding, &back);
  PhysicsToProto(*physics, &back);
  EXPECT_EQ(testing::Differences(spec, back), "");
}

TEST(Convert, EveryRibbonFieldRoundTripsForBothLengths) {
  pb::RibbonSpec fixed;
  fixed.set_segments(62);  // A multiple of the spacing the walk picks (31).
  pb::RibbonSpec variable;
  variable.mutable_variable()->set_min_segments(62);
  variable.mutable_variable()->set_max_segments(310);
  for (pb::RibbonSpec spec : {fixed, variable}) {
    testing::SetUnsetFieldsOffDefault(&spec);
    ASSERT_THAT(testing::FieldsAtDefault(spec), IsEmpty()) << spec.ShortDebugString();
    Result<RibbonLayout> layout = LayoutFromProto(spec);
    ASSERT_TRUE(layout.ok()) << layout.error();
    EXPECT_EQ(testing::Differences(spec, LayoutToProto(*layout)), "");
  }
}

TEST(SchemaWalk, FindsWhatIsLeftAtItsDefault) {
  // The walk itself: an unset field and a field set to its default are both reported.
  pb::SimulationSpec spec;
  testing::SetUnsetFieldsOffDefault(&spec);
  spec.clear_erp();
  spec.set_steps(1500);
  EXPECT_THAT(testing::FieldsAtDefault(spec), ElementsAre("steps", "erp"));
}

TEST(MessageIo, TextFormatErrorsNameLineAndColumn) {
  pb::Genome genome;
  Status parsed = ParseMessage("id: 3\nnodes { id: 1 kindd: INPUT }\n", "g.txtpb", &genome);
  ASSERT_FALSE(parsed.ok());
  EXPECT_THAT(parsed.error(), HasSubstr("g.txtpb:2:"));
  EXPECT_THAT(parsed.error(), HasSubstr("kindd"));
}

TEST(MessageIo, AValueTheParserRefusesNamesItsField) {
  pb::Genome genome;
  // The parser says "Expected integer, got: -" for a negative unsigned value, and no more.
  Status parsed = ParseMessage("id: 3\nnodes {\n  id:  -1 }\n", "g.txtpb", &genome);
  ASSERT_FALSE(parsed.ok());
  EXPECT_THAT(parsed.error(), HasSubstr("g.txtpb:3:8: field id: Expected integer"));
  // An unknown field is named by the parser itself, once.
  parsed = ParseMessage("idd: 3\n", "g.txtpb", &genome);
  ASSERT_FALSE(parsed.ok());
  EXPECT_THAT(parsed.error(), Not(HasSubstr("field idd")));
}

TEST(MessageIo, ReadsJsonToo) {
  pb::Genome genome;
  Status parsed =
      ParseMessage(R"({"id": 4, "nodes": [{"id": 0, "kind": "INPUT"}]})", "g.json", &genome);
  ASSERT_TRUE(parsed.ok()) << parsed.error();
  EXPECT_EQ(genome.id(), 4u);
  EXPECT_EQ(genome.nodes(0).kind(), pb::INPUT);
  EXPECT_FALSE(ParseMessage(R"({"id": "x"})", "g.json", &genome).ok());
}

}  // namespace
}  // namespace ribo
