// The metric families, made once; Update sets them from a snapshot.
#include "master/sweep/sweep_metrics.h"

#include <algorithm>

namespace ribo {

void SweepMetrics::Total::Reach(double total) {
  if (total > seen) counter->Increment(total - seen);
  seen = std::max(seen, total);
}

SweepMetrics::Total& SweepMetrics::AddTotal(const char* name, const char* help) {
  auto& family = prometheus::BuildCounter().Name(name).Help(help).Register(*registry_);
  totals_.push_back(std::make_unique<Total>());
  totals_.back()->counter = &family.Add({});
  return *totals_.back();
}

prometheus::Gauge& SweepMetrics::AddGauge(const char* name, const char* help) {
  return prometheus::BuildGauge().Name(name).Help(help).Register(*registry_).Add({});
}

SweepMetrics::SweepMetrics()
    : evaluations_(
          &AddTotal("ribo_evaluations_total", "Robots' outcomes accepted, cache hits included")),
      cache_hits_(&AddTotal("ribo_cache_hits_total",
                            "Outcomes taken from the fold-pattern cache instead of a worker")),
      jobs_sent_(&AddTotal("ribo_jobs_sent_total", "Jobs sent to workers, resent ones included")),
      results_(&AddTotal("ribo_results_total", "First results of jobs, passed on")),
      resent_(&AddTotal("ribo_jobs_resent_total",
                        "Jobs sent again after a lost worker or a missed deadline")),
      backups_(&AddTotal("ribo_backups_total", "Backup copies sent of jobs out too long")),
      workers_lost_(&AddTotal("ribo_workers_lost_total", "Workers lost (silent or unreachable)")),
      faulty_(&AddTotal("ribo_faulty_results_total", "Impossible results refused")),
      verified_(&AddTotal("ribo_verified_jobs_total", "Jobs whose answer two workers gave")),
      disagreements_(&AddTotal("ribo_verification_disagreements_total",
                               "Answers to a verified job unlike every other so far")),
      cache_entries_(&AddGauge("ribo_cache_entries", "Fold patterns the cache holds")),
      jobs_in_flight_(&AddGauge("ribo_jobs_in_flight", "Jobs out with workers")),
      workers_(&AddGauge("ribo_workers_connected", "Workers connected")),
      quarantined_(
          &AddGauge("ribo_workers_quarantined", "Workers refused for the rest of the sweep")),
      generations_done_(&AddGauge("ribo_run_generations_done", "Run-generations written")),
      generations_total_(&AddGauge("ribo_run_generations", "Run-generations of the whole sweep")),
      runs_done_(&AddGauge("ribo_runs_done", "Runs finished")),
      runs_total_(&AddGauge("ribo_runs", "Runs of the whole sweep")),
      best_family_(&prometheus::BuildGauge()
                        .Name("ribo_best_fitness")
                        .Help("Best fitness of any run of the treatment so far (eq. 1, m)")
                        .Register(*registry_)) {}

void SweepMetrics::Update(const SweepSnapshot& now) {
  const SweepProgress& p = now.progress;
  const DispatcherCounters& c = now.counters;
  const auto d = [](std::uint64_t v) { return static_cast<double>(v); };
  evaluations_->Reach(d(p.evaluations));
  cache_hits_->Reach(d(p.cache_hits));
  jobs_sent_->Reach(d(c.jobs_sent));
  results_->Reach(d(c.results));
  resent_->Reach(d(c.resent));
  backups_->Reach(d(c.backups));
  workers_lost_->Reach(d(c.workers_lost));
  faulty_->Reach(d(c.faulty));
  verified_->Reach(d(c.verified));
  disagreements_->Reach(d(c.disagreements));
  cache_entries_->Set(d(p.cache_entries));
  jobs_in_flight_->Set(static_cast<double>(now.jobs_in_flight));
  workers_->Set(static_cast<double>(now.workers));
  quarantined_->Set(d(c.quarantined));
  generations_done_->Set(d(p.generations_done));
  generations_total_->Set(d(p.generations_total));
  runs_done_->Set(p.runs_done);
  runs_total_->Set(p.runs_total);
  for (const auto& [treatment, fitness] : now.best) {
    prometheus::Gauge*& gauge = best_[treatment];
    if (!gauge) gauge = &best_family_->Add({{"treatment", treatment}});
    gauge->Set(fitness);
  }
}

}  // namespace ribo
