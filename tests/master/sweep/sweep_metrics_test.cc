// A sweep's snapshots as Prometheus metrics: totals only grow, by what they grew; levels follow;
// a treatment's best appears with its first value.
#include "master/sweep/sweep_metrics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <prometheus/text_serializer.h>

namespace ribo {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::string Text(const SweepMetrics& metrics) {
  return prometheus::TextSerializer().Serialize(metrics.registry()->Collect());
}

TEST(SweepMetrics, SnapshotsBecomeCountersAndGauges) {
  SweepMetrics metrics;
  SweepSnapshot s;
  s.progress.evaluations = 120;
  s.progress.cache_hits = 20;
  s.progress.generations_done = 3;
  s.progress.generations_total = 40;
  s.progress.runs_total = 4;
  s.counters.jobs_sent = 101;
  s.counters.quarantined = 1;
  s.workers = 2;
  s.jobs_in_flight = 4;
  s.best = {{"60x30", 12.5}};
  metrics.Update(s);
  s.progress.evaluations = 150;
  s.jobs_in_flight = 1;
  s.best = {{"60x30", 14.0}, {"60x10", 3.0}};
  metrics.Update(s);
  s.progress.evaluations = 149;  // A total never goes back.
  metrics.Update(s);
  const std::string text = Text(metrics);
  EXPECT_THAT(text,
              HasSubstr("# TYPE ribo_evaluations_total counter\nribo_evaluations_total 150\n"));
  EXPECT_THAT(text, HasSubstr("ribo_cache_hits_total 20\n"));
  EXPECT_THAT(text, HasSubstr("ribo_jobs_sent_total 101\n"));
  EXPECT_THAT(text, HasSubstr("# TYPE ribo_jobs_in_flight gauge\nribo_jobs_in_flight 1\n"));
  EXPECT_THAT(text, HasSubstr("ribo_workers_connected 2\n"));
  EXPECT_THAT(text, HasSubstr("ribo_workers_quarantined 1\n"));
  EXPECT_THAT(text, HasSubstr("ribo_run_generations_done 3\n"));
  EXPECT_THAT(text, HasSubstr("ribo_run_generations 40\n"));
  EXPECT_THAT(text, HasSubstr("ribo_best_fitness{treatment=\"60x30\"} 14\n"));
  EXPECT_THAT(text, HasSubstr("ribo_best_fitness{treatment=\"60x10\"} 3\n"));
}

TEST(SweepMetrics, ATreatmentWithoutAGenerationHasNoBestYet) {
  SweepMetrics metrics;
  metrics.Update({});
  EXPECT_THAT(Text(metrics), Not(HasSubstr("ribo_best_fitness{")));
}

}  // namespace
}  // namespace ribo
