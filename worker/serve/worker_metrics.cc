// The worker's metric families, made once.
#include "worker/serve/worker_metrics.h"

namespace ribo {
namespace {

prometheus::Counter* Counter(prometheus::Registry& registry, const char* name, const char* help) {
  return &prometheus::BuildCounter().Name(name).Help(help).Register(registry).Add({});
}

// Increases `counter` by what `total` grew past `seen`.
void Grow(prometheus::Counter* counter, std::uint64_t total, std::uint64_t seen) {
  if (total > seen) counter->Increment(static_cast<double>(total - seen));
}

}  // namespace

WorkerMetrics::WorkerMetrics()
    : jobs_(Counter(*registry_, "ribo_worker_jobs_total", "Jobs received from a master")),
      results_(Counter(*registry_, "ribo_worker_results_total", "Results sent to a master")),
      connections_(Counter(*registry_, "ribo_worker_connections_total",
                           "Connections opened to a master (a lost or restarted one: another)")),
      welcomed_(&prometheus::BuildGauge()
                     .Name("ribo_worker_welcomed")
                     .Help("1 while a master has welcomed this worker's connection")
                     .Register(*registry_)
                     .Add({})) {}

void WorkerMetrics::Update(const ServeProgress& now) {
  Grow(jobs_, now.jobs_received, seen_.jobs_received);
  Grow(results_, now.results_sent, seen_.results_sent);
  Grow(connections_, now.connections, seen_.connections);
  welcomed_->Set(now.welcomed ? 1.0 : 0.0);
  seen_ = now;
}

}  // namespace ribo
