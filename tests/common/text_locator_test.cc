// Field locations of text-format files, by path.
#include "common/proto/text_locator.h"

#include <gtest/gtest.h>

#include "common/proto/message_io.h"
#include "ribo/v1/sweep.pb.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;

constexpr char kText[] = R"(name: "x"
treatment { name: "a" }
treatment {
  name: "b"
  ribbon { segments: 60 }
}
)";

class TextLocatorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(ParseTextWithLocations(kText, "f.txtpb", &sweep_, &tree_).ok());
  }
  pb::Sweep sweep_;
  google::protobuf::TextFormat::ParseInfoTree tree_;
};

TEST_F(TextLocatorTest, FindsWhereEachFieldWasWritten) {
  const TextLocator at("f.txtpb", pb::Sweep::descriptor(), tree_);
  EXPECT_EQ(at.Exactly({{"name"}}), "f.txtpb:1:1");
  EXPECT_EQ(at.Exactly({{"treatment", 1}, {"name"}}), "f.txtpb:4:3");
  EXPECT_EQ(at.Exactly({{"treatment", 1}, {"ribbon"}, {"segments"}}), "f.txtpb:5:12");
  EXPECT_EQ(at.Exactly({{"treatment"}}), "f.txtpb:2:1");  // A repeated field's first element.
  // Not written, or not a field at all.
  EXPECT_EQ(at.Exactly({{"treatment", 0}, {"ribbon"}}), std::nullopt);
  EXPECT_EQ(at.Exactly({{"treatment", 0}, {"no_such_field"}}), std::nullopt);
  EXPECT_EQ(at.Exactly({{"generations"}}), std::nullopt);
}

TEST_F(TextLocatorTest, FallsBackToTheDeepestStepWritten) {
  const TextLocator at("f.txtpb", pb::Sweep::descriptor(), tree_);
  EXPECT_EQ(at.Nearest({{"treatment", 0}, {"ribbon"}, {"segments"}}), "f.txtpb:2:1");
  EXPECT_EQ(at.Nearest({{"generations"}}), "f.txtpb");
  EXPECT_EQ(TextLocator::Name({{"treatment", 1}, {"ribbon"}, {"segments"}}),
            "treatment[1].ribbon.segments");
}

}  // namespace
}  // namespace ribo
