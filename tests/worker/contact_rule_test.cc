// The contact readings: which box pairs make contacts, and of what kind, from the folded pose.
#include "worker/sim/contact_rule.h"

#include <gtest/gtest.h>

namespace ribo {
namespace {

// A unit box of `part` holding segment `segment`, centred at x.
PartBox Box(std::uint32_t part, std::uint32_t segment, double x) {
  PartBox box;
  box.center = Eigen::Vector3d(x, 0, 0);
  box.half_extents = Eigen::Vector3d(0.5, 0.5, 0.5);
  box.part = part;
  box.first_segment = box.last_segment = segment;
  return box;
}

// Parts 0, 1, 2 of two boxes each (segments 0-5); segment 4 (part 2) sits inside segment 0
// (part 0) and segment 3 (part 1) inside segment 1 (part 0); every other box stands apart.
std::vector<PartBox> Boxes() {
  return {Box(0, 0, 0.0),  Box(0, 1, 10.0), Box(1, 2, 20.0),
          Box(1, 3, 10.2), Box(2, 4, 0.3),  Box(2, 5, 40.0)};
}

ContactRule Rule(PartContacts reading, CollisionMode collisions = CollisionMode::kOn) {
  return ContactRule(Boxes(), collisions, reading, 0.001);
}

TEST(ContactRule, ThePapersReadingGivesFullContactsToEveryPairButAtAHinge) {
  const std::vector<PartBox> b = Boxes();
  const ContactRule rule = Rule(PartContacts::kAllParts);
  EXPECT_TRUE(rule.parts_collide());
  EXPECT_EQ(rule.Between(b[0], b[4]), PairContact::kFull);
  EXPECT_EQ(rule.Between(b[1], b[3]), PairContact::kFull);
  EXPECT_EQ(rule.Between(b[0], b[1]), PairContact::kNone);  // One part.
  EXPECT_EQ(rule.Between(b[1], b[2]), PairContact::kNone);  // They meet at a hinge.
  EXPECT_TRUE(rule.overlapping().empty());                  // Not needed, not searched.
}

TEST(ContactRule, OverlapsAreTheInterpenetratingPairsOfDifferentParts) {
  const ContactRule rule = Rule(PartContacts::kOverlapsUnpushed);
  using Pair = std::pair<std::uint32_t, std::uint32_t>;
  EXPECT_EQ(rule.overlapping(), (std::vector<Pair>{{0, 4}, {1, 3}}));
}

TEST(ContactRule, OverlappingPairsMakeNoContactsOrUnpushedOnes) {
  const std::vector<PartBox> b = Boxes();
  const ContactRule ignored = Rule(PartContacts::kOverlapsIgnored);
  const ContactRule unpushed = Rule(PartContacts::kOverlapsUnpushed);
  for (const auto& [i, j] : {std::pair{0, 4}, std::pair{1, 3}}) {
    EXPECT_EQ(ignored.Between(b[i], b[j]), PairContact::kNone);
    EXPECT_EQ(ignored.Between(b[j], b[i]), PairContact::kNone);  // Either order.
    EXPECT_EQ(unpushed.Between(b[i], b[j]), PairContact::kUnpushed);
  }
  EXPECT_EQ(ignored.Between(b[0], b[5]), PairContact::kFull);
  EXPECT_EQ(unpushed.Between(b[2], b[5]), PairContact::kFull);
}

TEST(ContactRule, BoxesThatOnlyTouchDoNotOverlap) {
  // Face to face, 1 mm within the tolerance: not inside each other.
  const std::vector<PartBox> boxes = {Box(0, 0, 0.0), Box(2, 5, 0.9995)};
  const ContactRule rule(boxes, CollisionMode::kOn, PartContacts::kOverlapsIgnored, 0.001);
  EXPECT_TRUE(rule.overlapping().empty());
  EXPECT_EQ(rule.Between(boxes[0], boxes[1]), PairContact::kFull);
}

TEST(ContactRule, NeighboursIgnoredDropsPartsOneMotorApart) {
  const std::vector<PartBox> b = Boxes();
  const ContactRule rule = Rule(PartContacts::kNeighboursIgnored);
  EXPECT_EQ(rule.Between(b[1], b[3]), PairContact::kNone);  // Parts 0 and 1.
  EXPECT_EQ(rule.Between(b[0], b[4]), PairContact::kFull);  // Parts 0 and 2.
}

TEST(ContactRule, GroundOnlyAndCollisionsOffMakeNoContactsBetweenParts) {
  const std::vector<PartBox> b = Boxes();
  for (const ContactRule& rule :
       {Rule(PartContacts::kGroundOnly), Rule(PartContacts::kAllParts, CollisionMode::kOff),
        Rule(PartContacts::kOverlapsUnpushed, CollisionMode::kOff)}) {
    EXPECT_FALSE(rule.parts_collide());
    EXPECT_EQ(rule.Between(b[0], b[4]), PairContact::kNone);
    EXPECT_EQ(rule.Between(b[0], b[5]), PairContact::kNone);
  }
}

}  // namespace
}  // namespace ribo
