// SweepCore: all runs of a sweep as one source of evaluation jobs. Runs start in order and
// progress independently, so that while some wait at their generation barrier the jobs of
// others keep the workers busy. Repeated fold patterns are answered from a cache. Pure: no
// sockets, files or clocks; the shell persists what TakeCompleted returns.
#pragma once

#include <google/protobuf/arena.h>

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/net/envelope.h"
#include "common/util/result.h"
#include "master/sweep/outcome_cache.h"
#include "master/sweep/parallel_for.h"
#include "master/sweep/run_driver.h"
#include "master/sweep/sweep_plan.h"
#include "ribo/v1/ribo.pb.h"
#include "ribo/v1/sweep.pb.h"

namespace ribo {

struct SweepOptions {
  std::uint32_t max_active_runs = 64;  // Runs in progress at once (bounds memory and queue).
  bool cache = true;                   // Answer repeated fold patterns without evaluating.
  // Outcomes kept per treatment; when full the least recently used goes (OutcomeCache).
  std::size_t cache_capacity = 100000;
  // Threads beside the caller that decode genomes into fold patterns for the cache (0: the
  // caller alone). Any number gives the same sweep.
  std::size_t decode_threads = 0;
  // The share of jobs that a second worker evaluates too (--verify-share), chosen by each
  // run's seed: 0 none, 1 all. The outcome of a job is the same either way.
  double verify_share = 0.0;
};

// A generation that finished: what the shell writes and logs.
struct CompletedGeneration {
  std::uint32_t run = 0;  // Index in SweepPlan::runs.
  // The checkpoint lives on its own arena: built from thousands of small messages, it is then
  // allocated and freed in a few blocks.
  std::shared_ptr<google::protobuf::Arena> arena;
  ::ribo::v1::RunCheckpoint* checkpoint = nullptr;
  std::uint64_t cache_lookups = 0;  // Of that generation.
  std::uint64_t cache_hits = 0;
  // Seconds the workers reported computing the generation's evaluated robots (cache misses);
  // what the generation cost, whatever the number of workers.
  double compute_seconds = 0.0;
};

struct SweepProgress {
  std::uint32_t runs_done = 0;
  std::uint32_t runs_total = 0;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> active;  // (run index, generation).
  std::uint64_t evaluations = 0;  // Outcomes accepted, cache hits included.
  std::uint64_t cache_hits = 0;
  std::uint64_t cache_entries = 0;     // Held now, over all treatments.
  std::uint64_t cache_evictions = 0;   // Least recently used entries dropped so far.
  std::optional<double> best_fitness;  // Over all runs so far.
  std::uint64_t generations_done = 0;
  std::uint64_t generations_total = 0;
};

class SweepCore {
 public:
  // `checkpoints` maps run indices to their last saved state; other runs start fresh.
  static Result<SweepCore> Create(
      const SweepPlan& plan, const std::map<std::uint32_t, ::ribo::v1::RunCheckpoint>& checkpoints,
      const SweepOptions& options);

  // The next job to evaluate, or nothing when every run in progress waits for results (or all
  // are done). The serialised job has its key, robot, ribbon and simulation; the dispatcher
  // adds the sweep id, epoch and attempt.
  std::optional<OutgoingJob> NextJob();

  // Takes the result of a job this core handed out and has not had answered; other results are
  // ignored. An impossible result is refused as faulty (see ResultVerdict) and the job stays
  // unanswered. With the cache on, the outcome is cached under the fold pattern this core
  // decoded, whatever pattern the result names. `origin` says which worker gave it and whether
  // another confirmed it, so that a worker quarantined later can be undone. Fails only on a
  // result NEAT refuses (a bug, reported with the job's key).
  Result<ResultVerdict> Accept(const ::ribo::v1::EvaluationResult& result,
                               const ResultOrigin& origin = {});
  // Whether Accept would refuse `result` as faulty, taking nothing.
  ResultVerdict Check(const ::ribo::v1::EvaluationResult& result) const;
  // `worker` gave an answer two others contradicted: its unverified outcomes leave the cache,
  // and those of generations still open (its own, and cache hits on them) are taken back and
  // their jobs handed out again.
  void Quarantine(const std::string& worker);
  // Outcomes taken back so far by Quarantine.
  std::uint64_t retracted() const { return retracted_; }

  std::vector<CompletedGeneration> TakeCompleted();
  // What the core met that the shell should say: a genome that builds no robot (NEAT never
  // breeds one; it scores 0), with why.
  std::vector<std::string> TakeNotes();
  // A failure of the core's own bookkeeping (a bug): the sweep cannot go on correctly. The first
  // one; the shell stops the sweep with it.
  const std::optional<Error>& fault() const { return fault_; }
  bool Done() const { return runs_done_ == plan_.runs.size(); }
  SweepProgress Progress() const;
  // The final best fitness of each finished run (by run index), for the summary.
  const std::vector<std::optional<double>>& final_best() const { return final_best_; }

 private:
  SweepCore(const SweepPlan& plan, const SweepOptions& options);
  // Starts run `run` (an index in the plan) from its seed.
  Status StartRun(std::uint32_t run);
  // Decodes, answers from the cache or queues the jobs a run hands out.
  void Enqueue(std::uint32_t run, const std::vector<Job>& jobs);
  // Keeps the first failure of the core's own doing.
  void Fault(const Error& error);
  // Why `result` cannot be the outcome of the job whose pattern the core decoded (empty when
  // the cache is off), or nothing.
  Status Implausible(const ::ribo::v1::EvaluationResult& result, const std::string& key) const;
  // Counts run `run` finished; the last of its treatment releases the treatment's cache.
  void Finished(std::uint32_t run);
  // Records an outcome; `worker` names the worker it rests on when no other confirmed it.
  Result<bool> Record(std::uint32_t run, const JobKey& key, const JobOutcome& outcome,
                      const std::string& worker = {});
  // Whether a second worker must evaluate this job too (verify_share, by the run's seed).
  bool ToVerify(std::uint32_t run, const JobKey& key) const;
  void Refill();

  const SweepPlan& plan_;
  SweepOptions options_;
  std::map<std::uint32_t, RunDriver> active_;
  std::uint32_t next_run_ = 0;  // The next run to start, in plan order.
  std::uint32_t runs_done_ = 0;
  std::vector<std::optional<double>> final_best_;
  std::vector<std::string> notes_;
  std::optional<Error> fault_;
  std::deque<OutgoingJob> ready_;
  // Jobs handed out and not answered, with the cache key the core decoded (with the cache): the
  // fold pattern, and the drives with the co-evolved controller.
  std::map<SweepJobKey, std::string> pending_;
  // Each job is built here, serialised, and cleared (held by pointer: arenas do not move).
  std::unique_ptr<ReusableArena> scratch_ = std::make_unique<ReusableArena>();
  // Per treatment, the ribbon and simulation fields of its jobs, serialised once: they close
  // every job's bytes (the highest field numbers come last, so the bytes stay canonical).
  std::vector<std::string> job_tail_;
  std::vector<OutcomeCache> cache_;  // Per treatment.
  // Per treatment, its runs not finished: at 0 no lookup can come, and its cache is released.
  std::vector<std::uint32_t> runs_unfinished_;
  // Decodes a batch of genomes at once (a pointer: SweepCore moves, the pool's threads not).
  std::unique_ptr<ParallelFor> decode_;
  // Per active run, the outcomes of its current generation that rest on one worker's word:
  // individual -> that worker (routing id). Cleared when the generation completes.
  std::map<std::uint32_t, std::map<std::uint32_t, std::string>> unverified_;
  std::uint64_t retracted_ = 0;
  std::map<std::uint32_t, std::pair<std::uint64_t, std::uint64_t>>
      generation_cache_;                                // Lookups, hits.
  std::map<std::uint32_t, double> generation_compute_;  // Worker seconds of the generation.
  std::vector<CompletedGeneration> completed_;
  std::uint64_t evaluations_ = 0;
  std::uint64_t cache_hits_ = 0;
  std::uint64_t generations_done_ = 0;
  std::optional<double> best_;
};

}  // namespace ribo
