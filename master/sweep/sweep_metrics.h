// SweepMetrics: a sweep's state as Prometheus metrics, for `ribo-master run --metrics-bind`.
// The loop hands it a snapshot each turn; totals become counters (increased by what they grew
// since the last snapshot), levels gauges. Names and labels: docs/reference/metrics.md.
#pragma once

#include <prometheus/counter.h>
#include <prometheus/gauge.h>
#include <prometheus/registry.h>

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "master/cluster/dispatcher_core.h"
#include "master/sweep/sweep_core.h"

namespace ribo {

struct SweepSnapshot {
  SweepProgress progress;
  DispatcherCounters counters;
  std::size_t workers = 0;
  std::size_t jobs_in_flight = 0;
  // Each treatment's best fitness so far, for those with a generation written.
  std::vector<std::pair<std::string, double>> best;
};

class SweepMetrics {
 public:
  SweepMetrics();

  std::shared_ptr<prometheus::Registry> registry() const { return registry_; }
  void Update(const SweepSnapshot& now);

 private:
  // A counter fed from a running total.
  struct Total {
    prometheus::Counter* counter = nullptr;
    double seen = 0.0;
    void Reach(double total);
  };
  Total& AddTotal(const char* name, const char* help);
  prometheus::Gauge& AddGauge(const char* name, const char* help);

  std::shared_ptr<prometheus::Registry> registry_ = std::make_shared<prometheus::Registry>();
  std::vector<std::unique_ptr<Total>> totals_;
  Total* evaluations_;
  Total* cache_hits_;
  Total* jobs_sent_;
  Total* results_;
  Total* resent_;
  Total* backups_;
  Total* workers_lost_;
  Total* faulty_;
  Total* verified_;
  Total* disagreements_;
  prometheus::Gauge* cache_entries_;
  prometheus::Gauge* jobs_in_flight_;
  prometheus::Gauge* workers_;
  prometheus::Gauge* quarantined_;
  prometheus::Gauge* generations_done_;
  prometheus::Gauge* generations_total_;
  prometheus::Gauge* runs_done_;
  prometheus::Gauge* runs_total_;
  prometheus::Family<prometheus::Gauge>* best_family_;
  std::map<std::string, prometheus::Gauge*> best_;  // A series a treatment, from its first value.
};

}  // namespace ribo
