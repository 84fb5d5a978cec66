// The broad phase finds every pair the collision rule allows whose bounds overlap, no others.
#include "worker/sim/broad_phase.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "common/util/rng.h"

namespace ribo {
namespace {

using Pairs = std::vector<std::pair<std::uint32_t, std::uint32_t>>;

// `per_part` boxes in each of `parts` parts, consecutive segments.
std::vector<PartBox> Chain(std::uint32_t parts, std::uint32_t per_part) {
  std::vector<PartBox> boxes;
  for (std::uint32_t p = 0; p < parts; ++p) {
    for (std::uint32_t b = 0; b < per_part; ++b) {
      PartBox box;
      box.part = p;
      box.first_segment = box.last_segment = p * per_part + b;
      boxes.push_back(box);
    }
  }
  return boxes;
}

// The rule of `boxes` under the paper's reading, with collisions on or off.
ContactRule RuleOf(const std::vector<PartBox>& boxes, bool collide) {
  return ContactRule(boxes, collide ? CollisionMode::kOn : CollisionMode::kOff,
                     PartContacts::kAllParts, FoldingConfig{}.overlap_tolerance_m);
}

Aabb At(double x, double z = 1.0, double half = 0.5) {
  return {x - half, x + half, -half, half, z - half, z + half};
}

TEST(BroadPhase, GroundedBoxesReachDownToTheGround) {
  const std::vector<PartBox> boxes = Chain(1, 3);
  const BroadPhase broad(boxes, RuleOf(boxes, true));
  const std::vector<Aabb> bounds = {At(0, 0.5), At(1, 0.6), At(2, 0.4)};
  std::vector<std::uint32_t> grounded;
  broad.FindGrounded(bounds, 0.0, &grounded);
  EXPECT_EQ(grounded, (std::vector<std::uint32_t>{0, 2}));
}

TEST(BroadPhase, OverlappingBoxesOfDifferentPartsPairUp) {
  const std::vector<PartBox> boxes = Chain(3, 2);  // Segments 0-1, 2-3, 4-5.
  BroadPhase broad(boxes, RuleOf(boxes, true));
  // Everything overlaps everything: only the rule decides.
  const std::vector<Aabb> bounds(6, At(0));
  Pairs pairs;
  broad.FindPairs(bounds, &pairs);
  // Same-part pairs (0,1) (2,3) (4,5) and hinge pairs (1,2) (3,4) are never asked for.
  const Pairs expected = {{0, 2}, {0, 3}, {1, 3}, {0, 4}, {0, 5},
                          {1, 4}, {1, 5}, {2, 4}, {2, 5}, {3, 5}};
  Pairs sorted_pairs = pairs;
  Pairs sorted_expected = expected;
  std::sort(sorted_pairs.begin(), sorted_pairs.end());
  std::sort(sorted_expected.begin(), sorted_expected.end());
  EXPECT_EQ(sorted_pairs, sorted_expected);

  BroadPhase off(boxes, RuleOf(boxes, false));
  off.FindPairs(bounds, &pairs);
  EXPECT_TRUE(pairs.empty());
}

TEST(BroadPhase, SeparateBoundsGiveNoPairs) {
  const std::vector<PartBox> boxes = Chain(3, 2);
  BroadPhase broad(boxes, RuleOf(boxes, true));
  std::vector<Aabb> bounds;
  for (int i = 0; i < 6; ++i) bounds.push_back(At(2.0 * i));
  Pairs pairs;
  broad.FindPairs(bounds, &pairs);
  EXPECT_TRUE(pairs.empty());
}

TEST(BroadPhase, AgreesWithTestingEveryPair) {
  // Random bounds: culling by part bounds never loses a pair, and the order is the rule's.
  Rng rng(7);
  const std::vector<PartBox> boxes = Chain(8, 4);
  BroadPhase broad(boxes, RuleOf(boxes, true));
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Aabb> bounds;
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      bounds.push_back(At(rng.Uniform(0, 10), rng.Uniform(0, 3), rng.Uniform(0.1, 1.0)));
    }
    // Every pair, in the order contacts are made: part pairs (p < q), then p's boxes, then q's.
    // The order is part of the physics (QuickStep takes the contact joints in it).
    Pairs expected;
    const std::uint32_t parts = boxes.back().part + 1;
    for (std::uint32_t p = 0; p < parts; ++p) {
      for (std::uint32_t q = p + 1; q < parts; ++q) {
        for (std::uint32_t i = 0; i < boxes.size(); ++i) {
          for (std::uint32_t j = 0; j < boxes.size(); ++j) {
            if (boxes[i].part == p && boxes[j].part == q && BoxesMayTouch(boxes[i], boxes[j]) &&
                Overlaps(bounds[i], bounds[j])) {
              expected.emplace_back(i, j);
            }
          }
        }
      }
    }
    Pairs pairs;
    broad.FindPairs(bounds, &pairs);
    EXPECT_EQ(pairs, expected) << "trial " << trial;
    Pairs again;
    broad.FindPairs(bounds, &again);
    EXPECT_EQ(pairs, again);
  }
}

}  // namespace
}  // namespace ribo
