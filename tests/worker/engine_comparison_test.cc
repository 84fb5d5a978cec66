// The fast engine against the reference build on a fixed set of 200 random legal fold patterns.
//
// The simulation is chaotic: a walking robot's path depends on the order in which QuickStep
// visits its constraints, which ODE draws from its random generator (ode_seed). The model leaves
// that order arbitrary, so the reference run again with another seed is as valid a simulation of
// the same robot as the first, and how far it lands from the first is the yardstick:
// - After the first second (100 steps), before chaos has grown, the centres of mass must agree
//   far more closely than the reseeded reference's do (median), and the worst tenth no worse
//   than the reseeded reference's worst tenth (90th percentile). A broken contact rule shows up
//   here: dropping a third of the ground contacts moves the median from 1e-13 m to 3 cm.
// - After 1,500 steps, fitness as evolution sees it, by rank (selection) and by value (offspring
//   shares): the Spearman correlation, the median absolute difference and the difference of the
//   means must be about as good as the reseeded reference's, or better.
// An engine within these bounds gives runs that differ from the reference's no more than the
// reference's own runs differ under a change the model does not fix.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "common/util/rng.h"
#include "common/util/sample_statistics.h"
#include "worker/sim/evaluate.h"

namespace ribo {
namespace {

struct Layout {
  std::uint32_t segments;
  std::uint32_t spacing;
};

Evaluation EvaluateWith(const FoldPattern& pattern, const Layout& layout, SimulationEngine engine,
                        std::uint32_t ode_seed, std::uint32_t steps = 1500) {
  EvaluationRequest request;
  request.robot = pattern;
  request.layout.segments = layout.segments;
  request.layout.motor_spacing = layout.spacing;
  request.physics.engine = engine;
  request.physics.ode_seed = ode_seed;
  request.physics.steps = steps;
  return Evaluate(request);
}

constexpr std::uint32_t kEarlySteps = 100;

TEST(EngineComparison, FastAgreesWithTheReferenceAsWellAsTheReferenceWithItself) {
  // 50 patterns for each layout, every other one folded densely so that the fold check rejects
  // some of them.
  const std::vector<Layout> layouts = {{60, 30}, {60, 15}, {60, 10}, {150, 30}};
  Rng rng(2013);
  std::vector<double> reference;
  std::vector<double> reseeded;
  std::vector<double> fast;
  std::vector<double> early_fast;  // |centre of mass, fast - reference| after the first second.
  std::vector<double> early_seed;
  int rejected = 0;
  for (const Layout& layout : layouts) {
    for (int i = 0; i < 50; ++i) {
      const FoldPattern pattern =
          RandomFoldPattern(rng, layout.segments, layout.spacing, i % 2 ? 0.9 : 0.1);
      const Evaluation r = EvaluateWith(pattern, layout, SimulationEngine::kReference, 0);
      const Evaluation f = EvaluateWith(pattern, layout, SimulationEngine::kFast, 0);
      ASSERT_EQ(f.status, r.status) << FormatFoldPattern(pattern);  // Same fold verdicts.
      if (r.status == EvaluationStatus::kFoldCollision) {
        EXPECT_EQ(f.collision, r.collision);
        ++rejected;
        continue;
      }
      ASSERT_EQ(r.status, EvaluationStatus::kOk) << FormatFoldPattern(pattern);
      EXPECT_LT((f.start_com - r.start_com).norm(), 1e-9);  // The same solid, same place.
      const Evaluation s = EvaluateWith(pattern, layout, SimulationEngine::kReference, 1);
      ASSERT_EQ(s.status, EvaluationStatus::kOk) << FormatFoldPattern(pattern);
      const auto early = [&](SimulationEngine engine, std::uint32_t seed) {
        return EvaluateWith(pattern, layout, engine, seed, kEarlySteps).end_com;
      };
      const Eigen::Vector3d early_r = early(SimulationEngine::kReference, 0);
      early_fast.push_back((early(SimulationEngine::kFast, 0) - early_r).norm());
      early_seed.push_back((early(SimulationEngine::kReference, 1) - early_r).norm());
      reference.push_back(r.fitness);
      reseeded.push_back(s.fitness);
      fast.push_back(f.fitness);
    }
  }
  const double rank_fast = Spearman(reference, fast);
  const double rank_seed = Spearman(reference, reseeded);
  const double diff_fast = MedianAbsDifference(reference, fast);
  const double diff_seed = MedianAbsDifference(reference, reseeded);
  const double mean_fast = Mean(fast) - Mean(reference);
  const double mean_seed = Mean(reseeded) - Mean(reference);
  std::printf(
      "%zu simulated, %d rejected by both | Spearman with the reference: fast %.3f, reseeded "
      "%.3f | median |difference|: fast %.3f, reseeded %.3f | difference of means: fast %+.3f, "
      "reseeded %+.3f\n",
      reference.size(), rejected, rank_fast, rank_seed, diff_fast, diff_seed, mean_fast, mean_seed);
  std::printf(
      "after %u steps, |centre of mass - the reference's| in m: median fast %.2e, reseeded %.2e; "
      "90th percentile fast %.2e, reseeded %.2e\n",
      kEarlySteps, Median(early_fast), Median(early_seed), Quantile(early_fast, 0.9),
      Quantile(early_seed, 0.9));
  EXPECT_LE(Median(early_fast), 0.1 * Median(early_seed));
  EXPECT_LE(Quantile(early_fast, 0.9), 1.25 * Quantile(early_seed, 0.9));
  EXPECT_GT(rejected, 0);  // The set includes designs the fold check discards.
  EXPECT_GE(rank_fast, rank_seed - 0.05);
  EXPECT_LE(diff_fast, 1.25 * diff_seed);
  EXPECT_LE(std::fabs(mean_fast), std::max(2.0 * std::fabs(mean_seed), 0.1));
}

}  // namespace
}  // namespace ribo
