// The bounded cache's least-recently-used order, and the decoding pool's one call per index.
#include "master/sweep/outcome_cache.h"

#include <gtest/gtest.h>

#include <atomic>
#include <vector>

#include "common/ribbon/seed_genome.h"
#include "master/sweep/cache_key.h"
#include "master/sweep/parallel_for.h"

namespace ribo {
namespace {

CachedOutcome Outcome(double fitness, std::string worker = {}) {
  JobOutcome outcome;
  outcome.fitness = fitness;
  return CachedOutcome{outcome, std::move(worker)};
}

TEST(OutcomeCache, TheLeastRecentlyUsedGoesWhenFull) {
  OutcomeCache cache(2);
  cache.Insert("a", Outcome(1));
  cache.Insert("b", Outcome(2));
  ASSERT_NE(cache.Find("a"), nullptr);  // "a" is now the most recent; "b" the least.
  cache.Insert("c", Outcome(3));
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_EQ(cache.evictions(), 1u);
  EXPECT_EQ(cache.Find("b"), nullptr);
  ASSERT_NE(cache.Find("a"), nullptr);
  EXPECT_EQ(cache.Find("a")->outcome.fitness, 1.0);
  EXPECT_EQ(cache.Find("c")->outcome.fitness, 3.0);
}

TEST(OutcomeCache, InsertingAKnownPatternReplacesItWithoutEvicting) {
  OutcomeCache cache(2);
  cache.Insert("a", Outcome(1));
  cache.Insert("b", Outcome(2));
  cache.Insert("a", Outcome(5));
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_EQ(cache.evictions(), 0u);
  EXPECT_EQ(cache.Find("a")->outcome.fitness, 5.0);
  cache.Insert("c", Outcome(3));  // "b" was used least recently.
  EXPECT_EQ(cache.Find("b"), nullptr);
}

TEST(OutcomeCache, EraseIfDropsWhatItSays) {
  OutcomeCache cache(10);
  cache.Insert("a", Outcome(1, "liar"));
  cache.Insert("b", Outcome(2));
  cache.Insert("c", Outcome(3, "liar"));
  cache.EraseIf([](const CachedOutcome& entry) { return entry.unverified_worker == "liar"; });
  EXPECT_EQ(cache.size(), 1u);
  EXPECT_EQ(cache.Find("a"), nullptr);
  EXPECT_NE(cache.Find("b"), nullptr);
  cache.Insert("a", Outcome(4));  // The index was kept in step.
  EXPECT_EQ(cache.Find("a")->outcome.fitness, 4.0);
}

TEST(OutcomeCache, ReleaseEmptiesItAndKeepsTheCounts) {
  OutcomeCache cache(1);
  cache.Insert("a", Outcome(1));
  cache.Insert("b", Outcome(2));
  cache.Release();
  EXPECT_EQ(cache.size(), 0u);
  EXPECT_EQ(cache.evictions(), 1u);
  EXPECT_EQ(cache.Find("b"), nullptr);
  cache.Insert("c", Outcome(3));  // Still usable, with its bound.
  cache.Insert("d", Outcome(4));
  EXPECT_EQ(cache.size(), 1u);
  EXPECT_EQ(cache.Find("d")->outcome.fitness, 4.0);
}

TEST(CacheKeyOfGenome, IsTheFoldPatternOrSaysWhyAGenomeBuildsNoRobot) {
  TreatmentPlan treatment;
  treatment.layout.segments = 60;
  treatment.layout.motor_spacing = 30;
  const Result<std::string> key = CacheKeyOfGenome(RibbonSeedGenome(false, 1.0), treatment);
  ASSERT_TRUE(key.ok()) << key.error();
  EXPECT_EQ(key->size(), 60u);  // The fold pattern, without drives.
  EXPECT_EQ(PatternOfKey(*key), *key);
  // A genome of the variable-length ribbon lacks nothing but has an output too many here.
  const Result<std::string> wrong = CacheKeyOfGenome(RibbonSeedGenome(true, 1.0), treatment);
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().find("needs 2 inputs (x, d) and 2 outputs (ud, lr)"), std::string::npos)
      << wrong.error();
}

TEST(ParallelFor, EveryIndexOnceForAnyNumberOfThreads) {
  for (const std::size_t threads : {0u, 1u, 3u}) {
    ParallelFor pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    // Many batches of varied size, so that threads finishing one meet the next.
    for (std::size_t n : {0u, 1u, 2u, 7u, 100u, 1000u}) {
      for (int repeat = 0; repeat < 20; ++repeat) {
        std::vector<std::atomic<int>> calls(n);
        pool.Run(n, [&](std::size_t i) { ++calls[i]; });
        for (std::size_t i = 0; i < n; ++i)
          ASSERT_EQ(calls[i], 1) << threads << " " << n << " " << i;
      }
    }
  }
}

}  // namespace
}  // namespace ribo
