// Self-avoiding folding against a brute force that folds every prefix with the project's own
// folding and fold check, and against the as-designed rule where nothing collides.
#include "common/ribbon/self_avoiding.h"

#include <gtest/gtest.h>

#include "common/ribbon/decode.h"
#include "common/ribbon/fold_collision.h"
#include "common/ribbon/geometry.h"
#include "common/util/rng.h"

namespace ribo {
namespace {

// Random outputs in [-1, 1] at every position, ranked.
std::vector<std::array<Fold, 5>> RandomChoices(Rng& rng, std::uint32_t segments, double threshold) {
  std::vector<std::array<Fold, 5>> choices(segments);
  for (auto& c : choices) c = RankedFolds(rng.Uniform(-1, 1), rng.Uniform(-1, 1), threshold);
  return choices;
}

// The stated rule, done the slow way: at each position the first choice in order with which
// the prefix folds without a collision ending at that position; when none, the first choice,
// and from there on as designed.
SelfAvoidingFolds BruteForce(const std::vector<std::array<Fold, 5>>& choices, std::uint32_t k,
                             const FoldingConfig& folding) {
  SelfAvoidingFolds out;
  out.pattern.assign(choices.size(), Fold::kNone);
  for (std::uint32_t p = 0; p < choices.size(); ++p) {
    const bool foldable = p > 0 && p % k != 0;
    // Position 0 and the motor boundaries have one choice: no fold.
    const std::vector<Fold> options = foldable
                                          ? std::vector<Fold>(choices[p].begin(), choices[p].end())
                                          : std::vector<Fold>{Fold::kNone};
    if (out.stuck) {
      out.pattern[p] = options[0];
      continue;
    }
    bool found = false;
    for (std::size_t c = 0; c < options.size() && !found; ++c) {
      FoldPattern trial = out.pattern;
      trial[p] = options[c];
      for (std::uint32_t q = p + 1; q < trial.size(); ++q) trial[q] = Fold::kNone;
      const auto collision =
          FindFoldCollision(FoldRibbon(trial, k, folding), folding.overlap_tolerance_m);
      // Segments after p are straight filler; only a collision up to p counts.
      if (collision && collision->second <= p) continue;
      out.pattern[p] = options[c];
      if (c > 0) out.fallbacks.push_back({p, options[0], options[c]});
      found = true;
    }
    if (!found) {
      out.stuck = p;
      out.pattern[p] = options[0];
    }
  }
  return out;
}

TEST(SelfAvoiding, TheFirstChoiceIsThePapersRule) {
  Rng rng(5);
  for (int i = 0; i < 10000; ++i) {
    const double ud = rng.Uniform(-1, 1);
    const double lr = rng.Uniform(-1, 1);
    ASSERT_EQ(RankedFolds(ud, lr, 0.4)[0], FoldFromOutputs(ud, lr, 0.4)) << ud << " " << lr;
  }
  // Ties: equal magnitudes fold left or right, a magnitude at the threshold does not fold.
  EXPECT_EQ(RankedFolds(0.7, 0.7, 0.4)[0], FoldFromOutputs(0.7, 0.7, 0.4));
  EXPECT_EQ(RankedFolds(0.4, 0.1, 0.4)[0], Fold::kNone);
  const std::array<Fold, 5> ranked = RankedFolds(0.9, -0.5, 0.4);
  EXPECT_EQ(ranked,
            (std::array<Fold, 5>{Fold::kUp, Fold::kRight, Fold::kNone, Fold::kLeft, Fold::kDown}));
}

TEST(SelfAvoiding, EqualsTheBruteForceOnRandomDesigns) {
  const FoldingConfig folding;
  int fell_back = 0;
  int stuck = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    Rng rng(seed);
    const std::uint32_t k = seed % 2 ? 5 : 10;
    // Mostly left folds: the ribbon coils onto itself, so that many folds must give way.
    std::vector<std::array<Fold, 5>> choices(6 * k);
    for (auto& c : choices) c = RankedFolds(rng.Uniform(-0.6, 0.6), rng.Uniform(0.0, 1.0), 0.4);
    const SelfAvoidingFolds fast = FoldSelfAvoiding(choices, k, folding);
    const SelfAvoidingFolds slow = BruteForce(choices, k, folding);
    ASSERT_EQ(FormatFoldPattern(fast.pattern), FormatFoldPattern(slow.pattern)) << seed;
    EXPECT_EQ(fast.fallbacks, slow.fallbacks) << seed;
    EXPECT_EQ(fast.stuck, slow.stuck) << seed;
    // What it folds is legal, unless it got stuck, and then the fold check finds it there.
    const auto collision =
        FindFoldCollision(FoldRibbon(fast.pattern, k, folding), folding.overlap_tolerance_m);
    if (fast.stuck) {
      ASSERT_TRUE(collision.has_value()) << seed;
      EXPECT_EQ(collision->second, *fast.stuck) << seed;
      ++stuck;
    } else {
      EXPECT_FALSE(collision.has_value()) << seed;
    }
    if (!fast.fallbacks.empty()) ++fell_back;
  }
  EXPECT_GT(fell_back, 10);  // The designs were hard enough to exercise the fallbacks.
}

TEST(SelfAvoiding, ADesignThatNeverCollidesFoldsAsDesigned) {
  const FoldingConfig folding;
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 200 && checked < 20; ++seed) {
    Rng rng(seed);
    const std::vector<std::array<Fold, 5>> choices = RandomChoices(rng, 60, 0.5);  // Few folds.
    FoldPattern designed(60, Fold::kNone);
    for (std::uint32_t p = 1; p < 60; ++p) {
      if (p % 10 != 0) designed[p] = choices[p][0];
    }
    if (FindFoldCollision(FoldRibbon(designed, 10, folding), folding.overlap_tolerance_m)) continue;
    const SelfAvoidingFolds folds = FoldSelfAvoiding(choices, 10, folding);
    EXPECT_EQ(folds.pattern, designed) << seed;
    EXPECT_TRUE(folds.fallbacks.empty()) << seed;
    EXPECT_FALSE(folds.stuck.has_value()) << seed;
    ++checked;
  }
  EXPECT_EQ(checked, 20);
}

}  // namespace
}  // namespace ribo
