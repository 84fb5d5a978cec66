#include "common/util/sample_statistics.h"

#include <gtest/gtest.h>

namespace ribo {
namespace {

TEST(SampleStatistics, MedianOfOddAndEvenSamples) {
  EXPECT_DOUBLE_EQ(Median({3, 1, 2}), 2);
  EXPECT_DOUBLE_EQ(Median({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(Median({-7}), -7);
}

TEST(SampleStatistics, QuantileIsTheNearestRankBelow) {
  const std::vector<double> v = {10, 0, 9, 1, 8, 2, 7, 3, 6, 4, 5};  // 0..10 shuffled.
  EXPECT_DOUBLE_EQ(Quantile(v, 0.0), 0);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.9), 9);
  EXPECT_DOUBLE_EQ(Quantile(v, 0.95), 9);  // floor(9.5)
  EXPECT_DOUBLE_EQ(Quantile(v, 1.0), 10);
}

TEST(SampleStatistics, MeanAndMedianAbsDifference) {
  EXPECT_DOUBLE_EQ(Mean({1, 2, 6}), 3);
  EXPECT_DOUBLE_EQ(MedianAbsDifference({1, 5, 0}, {2, 1, 0.5}), 1);  // |d| = 1, 4, 0.5
}

TEST(SampleStatistics, SpearmanOfSameReversedAndOneSwap) {
  const std::vector<double> a = {0.1, 5, 2, 9, -3};
  EXPECT_DOUBLE_EQ(Spearman(a, {1, 50, 20, 90, -30}), 1);  // Any increasing map keeps ranks.
  EXPECT_DOUBLE_EQ(Spearman(a, {-1, -50, -20, -90, 30}), -1);
  // Ranks 0 1 2 3 4 against 1 0 2 3 4: 1 - 6 * sum(d^2) / (n (n^2 - 1)) = 1 - 12 / 120.
  EXPECT_DOUBLE_EQ(Spearman({1, 2, 3, 4, 5}, {2, 1, 3, 4, 5}), 0.9);
}

}  // namespace
}  // namespace ribo
