// Schema messages <-> structs, and the schema defaults matching SPEC.md's struct defaults.
#include "common/proto/convert.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/proto/message_io.h"
#include "common/ribbon/seed_genome.h"

namespace ribo {
namespace {

using ::testing::HasSubstr;

TEST(Convert, GenomeRoundTrips) {
  Genome genome = RibbonSeedGenome(true, 0.5);
  genome.id = 17;
  genome.nodes.push_back({9, NodeKind::kHidden, Activation::kGaussian});
  genome.connections.push_back({77, 1, 9, -1.25, false});
  Result<Genome> back = GenomeFromProto(GenomeToProto(genome));
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(*back, genome);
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

TEST(MessageIo, TextFormatErrorsNameLineAndColumn) {
  pb::Genome genome;
  Result<bool> parsed = ParseMessage("id: 3\nnodes { id: 1 kindd: INPUT }\n", "g.txtpb", &genome);
  ASSERT_FALSE(parsed.ok());
  EXPECT_THAT(parsed.error(), HasSubstr("g.txtpb:2:"));
  EXPECT_THAT(parsed.error(), HasSubstr("kindd"));
}

TEST(MessageIo, ReadsJsonToo) {
  pb::Genome genome;
  Result<bool> parsed =
      ParseMessage(R"({"id": 4, "nodes": [{"id": 0, "kind": "INPUT"}]})", "g.json", &genome);
  ASSERT_TRUE(parsed.ok()) << parsed.error();
  EXPECT_EQ(genome.id(), 4u);
  EXPECT_EQ(genome.nodes(0).kind(), pb::INPUT);
  EXPECT_FALSE(ParseMessage(R"({"id": "x"})", "g.json", &genome).ok());
}

}  // namespace
}  // namespace ribo
