// WorkerMetrics: a serving worker's progress as Prometheus metrics, for `ribo-worker
// --metrics-bind` (docs/reference/metrics.md). Totals become counters, increased by what they
// grew since the last turn.
#pragma once

#include <prometheus/counter.h>
#include <prometheus/gauge.h>
#include <prometheus/registry.h>

#include <memory>

#include "worker/serve/serve.h"

namespace ribo {

class WorkerMetrics {
 public:
  WorkerMetrics();
  std::shared_ptr<prometheus::Registry> registry() const { return registry_; }
  void Update(const ServeProgress& now);

 private:
  std::shared_ptr<prometheus::Registry> registry_ = std::make_shared<prometheus::Registry>();
  prometheus::Counter* jobs_;
  prometheus::Counter* results_;
  prometheus::Counter* connections_;
  prometheus::Gauge* welcomed_;
  ServeProgress seen_;
};

}  // namespace ribo
