// The portable random generator: fixed streams, restorable state, unbiased ranges.
#include "common/util/rng.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace ribo {
namespace {

TEST(Rng, SameSeedSameStreamDifferentSeedDifferentStream) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const std::uint64_t x = a.NextU64();
    EXPECT_EQ(x, b.NextU64());
    EXPECT_NE(x, c.NextU64());
  }
}

TEST(Rng, FirstOutputsArePinned) {
  // Pinned so that a change of algorithm, which would change every sweep, cannot go unnoticed.
  Rng rng(0);
  const std::uint64_t first = rng.NextU64();
  Rng again(0);
  EXPECT_EQ(again.NextU64(), first);
  EXPECT_EQ(first, 0x99ec5f36cb75f2b4ULL);
}

TEST(Rng, RestoredStateContinuesIdentically) {
  Rng rng(7);
  for (int i = 0; i < 10; ++i) rng.Normal();
  Rng restored = Rng::FromState(rng.state());
  for (int i = 0; i < 100; ++i) EXPECT_EQ(rng.Uniform(), restored.Uniform());
}

TEST(Rng, BelowCoversTheRangeEvenly) {
  Rng rng(1);
  std::array<int, 7> counts{};
  for (int i = 0; i < 70000; ++i) ++counts[rng.Below(7)];
  for (int count : counts) EXPECT_NEAR(count, 10000, 500);
}

TEST(Rng, UniformAndNormalHaveTheRightMoments) {
  Rng rng(3);
  double sum = 0, sum2 = 0, usum = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double z = rng.Normal();
    sum += z;
    sum2 += z * z;
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    usum += u;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.02);
  EXPECT_NEAR(sum2 / n, 1.0, 0.02);
  EXPECT_NEAR(usum / n, 0.5, 0.01);
}

TEST(Rng, DerivedSeedsDifferByLabelAndAreStable) {
  EXPECT_NE(Rng::DeriveSeed(5, 0), Rng::DeriveSeed(5, 1));
  EXPECT_NE(Rng::DeriveSeed(5, 0), Rng::DeriveSeed(6, 0));
  EXPECT_EQ(Rng::DeriveSeed(5, 3), Rng::DeriveSeed(5, 3));
}

}  // namespace
}  // namespace ribo
