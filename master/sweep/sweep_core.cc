// The sweep's job source: run scheduling, decoding, the fitness cache.
#include "master/sweep/sweep_core.h"

#include <cmath>
#include <utility>

#include "common/proto/convert.h"
#include "common/proto/genome_wire.h"
#include "common/ribbon/fold_pattern.h"
#include "common/util/rng.h"
#include "master/sweep/cache_key.h"
#include "master/sweep/result_check.h"

namespace ribo {

namespace pb = ::ribo::v1;

SweepCore::SweepCore(const SweepPlan& plan, const SweepOptions& options)
    : plan_(plan),
      options_(options),
      final_best_(plan.runs.size()),
      cache_(plan.treatments.size(),
             OutcomeCache(std::max<std::size_t>(options.cache_capacity, 1))),
      runs_unfinished_(plan.treatments.size(), 0),
      decode_(std::make_unique<ParallelFor>(options.decode_threads)) {
  for (const RunId& id : plan_.runs) ++runs_unfinished_[id.treatment];
  for (const TreatmentPlan& treatment : plan_.treatments) {
    pb::EvaluationJob tail;
    *tail.mutable_ribbon() = treatment.ribbon;
    *tail.mutable_simulation() = treatment.simulation;
    job_tail_.push_back(tail.SerializeAsString());
  }
}

Result<SweepCore> SweepCore::Create(const SweepPlan& plan,
                                    const std::map<std::uint32_t, pb::RunCheckpoint>& checkpoints,
                                    const SweepOptions& options) {
  SweepCore core(plan, options);
  for (const auto& [run, checkpoint] : checkpoints) {
    if (run >= plan.runs.size())
      return Error{"a checkpoint names run " + std::to_string(run) +
                   ", which the sweep does not have"};
    const TreatmentPlan& treatment = plan.treatments[plan.runs[run].treatment];
    Result<RunDriver> driver = RunDriver::Restore(treatment, plan.generations, checkpoint);
    if (!driver) return driver.failure().Within(RunName(plan, plan.runs[run]) + ": ");
    core.generations_done_ += driver->records().size();
    core.evaluations_ += driver->records().empty() ? 0 : driver->records().back().evaluations();
    if (!driver->records().empty()) {
      const double best = driver->best_fitness();
      if (!core.best_ || best > *core.best_) core.best_ = best;
    }
    if (driver->finished()) {
      core.Finished(run);
      core.final_best_[run] = driver->best_fitness();
    } else {
      core.active_.emplace(run, std::move(driver).value());
    }
  }
  // Runs are started in order; a resumed sweep continues after the last one begun.
  core.next_run_ = checkpoints.empty() ? 0 : checkpoints.rbegin()->first + 1;
  for (std::uint32_t run = 0; run < core.next_run_; ++run) {
    if (!checkpoints.contains(run)) {
      if (Status started = core.StartRun(run); !started) return started.failure();
    }
  }
  return core;
}

Status SweepCore::StartRun(std::uint32_t run) {
  const RunId id = plan_.runs[run];
  Result<RunDriver> driver =
      RunDriver::Start(plan_.treatments[id.treatment], plan_.generations, RunSeed(plan_, id));
  if (!driver) return driver.failure().Within(RunName(plan_, id) + ": ");
  active_.emplace(run, std::move(driver).value());
  return Status::Ok();
}

std::optional<OutgoingJob> SweepCore::NextJob() {
  if (ready_.empty()) Refill();
  if (ready_.empty()) return std::nullopt;
  OutgoingJob job = std::move(ready_.front());
  ready_.pop_front();
  return job;
}

void SweepCore::Refill() {
  while (ready_.empty()) {
    bool handed_out = false;
    // Copy the keys: recording cache hits may finish runs and erase them.
    std::vector<std::uint32_t> runs;
    for (const auto& [run, driver] : active_) runs.push_back(run);
    for (std::uint32_t run : runs) {
      auto it = active_.find(run);
      if (it == active_.end()) continue;
      std::vector<Job> jobs = it->second.TakeJobs();
      if (jobs.empty()) continue;
      handed_out = true;
      Enqueue(run, jobs);
    }
    if (handed_out) continue;  // Cache hits may have completed generations with new jobs.
    if (next_run_ >= plan_.runs.size() || active_.size() >= options_.max_active_runs) return;
    // The plan was validated, so starting cannot fail; a run that did would never finish.
    if (Status started = StartRun(next_run_); !started) Fault(started.failure());
    ++next_run_;
  }
}

// Each job's genome lives in its run's population. A cache hit records a result at once, and
// the last one may complete the generation and replace the population; that is always the
// last job of the list, and nothing reads its genome after Record.
void SweepCore::Enqueue(std::uint32_t run, const std::vector<Job>& jobs) {
  const std::uint32_t t = plan_.runs[run].treatment;
  const TreatmentPlan& treatment = plan_.treatments[t];
  // The cache keys first, all at once: decoding is pure and most of what a lookup costs.
  // Nothing is recorded before every genome is read.
  const bool drives = treatment.controller == Controller::kCppnPhase;
  std::vector<Result<std::string>> keys(options_.cache ? jobs.size() : 0, Error{""});
  if (options_.cache) {
    decode_->Run(jobs.size(),
                 [&](std::size_t i) { keys[i] = CacheKeyOfGenome(*jobs[i].genome, treatment); });
  }
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const Job& job = jobs[i];
    scratch_->Reset();
    auto& message = *google::protobuf::Arena::CreateMessage<pb::EvaluationJob>(scratch_->get());
    message.mutable_key()->set_run(run);
    message.mutable_key()->set_generation(job.key.generation);
    message.mutable_key()->set_individual(job.key.individual);
    if (options_.cache) {
      if (!keys[i]) {
        // NEAT keeps genomes valid, so this is a bug; the robot scores 0 rather than stall the run.
        notes_.push_back(RunName(plan_, plan_.runs[run]) + " generation " +
                         std::to_string(job.key.generation) + " individual " +
                         std::to_string(job.key.individual) +
                         ": its genome builds no robot, so it scores 0: " + keys[i].error());
        JobOutcome invalid;
        invalid.status = pb::INVALID_INPUT;
        if (auto recorded = Record(run, job.key, invalid); !recorded) Fault(recorded.failure());
        continue;
      }
      std::string key = std::move(*keys[i]);
      auto& [lookups, hits] = generation_cache_[run];
      ++lookups;
      if (const CachedOutcome* hit = cache_[t].Find(key)) {
        ++hits;
        ++cache_hits_;
        JobOutcome outcome = hit->outcome;
        outcome.fold_pattern = PatternOfKey(key);
        if (auto recorded = Record(run, job.key, outcome, hit->unverified_worker); !recorded)
          Fault(recorded.failure());
        continue;
      }
      // The pattern alone does not tell a worker the drives: it decodes them from the genome.
      if (!drives) message.set_fold_pattern(PatternOfKey(key));
      pending_[{run, job.key.generation, job.key.individual}] = std::move(key);
    } else {
      pending_[{run, job.key.generation, job.key.individual}];
    }
    // Fields in number order, as the generated serializer writes them: key (3), then the genome
    // (5) or the pattern (6), then ribbon and simulation (7, 8).
    std::string bytes = message.SerializeAsString();
    // Without a cache the master need not know the pattern: the worker decodes the genome.
    if (!options_.cache || drives)
      AppendGenomeField(pb::EvaluationJob::kGenomeFieldNumber, *job.genome, &bytes);
    bytes += job_tail_[t];
    ready_.push_back(OutgoingJob{run, job.key.generation, job.key.individual, std::move(bytes),
                                 ToVerify(run, job.key)});
  }
}

Status SweepCore::Implausible(const pb::EvaluationResult& result, const std::string& key) const {
  const TreatmentPlan& treatment = plan_.treatments[plan_.runs[result.key().run()].treatment];
  return ImplausibleResult(result, treatment.layout, treatment.simulation.instability_limit_m(),
                           key.empty() ? std::string() : PatternOfKey(key));
}

bool SweepCore::ToVerify(std::uint32_t run, const JobKey& key) const {
  if (options_.verify_share <= 0.0) return false;
  if (options_.verify_share >= 1.0) return true;
  Rng pick(Rng::DeriveSeed(RunSeed(plan_, plan_.runs[run]),
                           (std::uint64_t{key.generation} << 32) | key.individual));
  return pick.Uniform() < options_.verify_share;
}

ResultVerdict SweepCore::Check(const pb::EvaluationResult& result) const {
  const std::uint32_t run = result.key().run();
  const auto pending = pending_.find(KeyOf(result.key()));
  if (pending == pending_.end() || !active_.contains(run)) return ResultVerdict{};
  if (Status plausible = Implausible(result, pending->second); !plausible) {
    return ResultVerdict{true, plausible.error()};
  }
  return ResultVerdict{};
}

void SweepCore::Quarantine(const std::string& worker) {
  if (worker.empty()) return;
  for (OutcomeCache& cache : cache_) {
    cache.EraseIf([&](const CachedOutcome& entry) { return entry.unverified_worker == worker; });
  }
  // Collected first: handing the jobs out may answer some from the cache and complete
  // generations, which changes unverified_.
  std::vector<std::pair<std::uint32_t, std::vector<Job>>> again;
  for (auto& [run, individuals] : unverified_) {
    std::vector<std::uint32_t> undone;
    for (auto it = individuals.begin(); it != individuals.end();) {
      if (it->second == worker) {
        undone.push_back(it->first);
        it = individuals.erase(it);
      } else {
        ++it;
      }
    }
    auto driver = active_.find(run);
    if (undone.empty() || driver == active_.end()) continue;
    std::vector<Job> jobs = driver->second.Retract(undone);
    retracted_ += jobs.size();
    evaluations_ -= std::min<std::uint64_t>(evaluations_, jobs.size());
    if (!jobs.empty()) again.emplace_back(run, std::move(jobs));
  }
  for (const auto& [run, jobs] : again) Enqueue(run, jobs);
}

Result<ResultVerdict> SweepCore::Accept(const pb::EvaluationResult& result,
                                        const ResultOrigin& origin) {
  const std::uint32_t run = result.key().run();
  const auto pending = pending_.find(KeyOf(result.key()));
  if (pending == pending_.end() || !active_.contains(run)) return ResultVerdict{};
  if (Status plausible = Implausible(result, pending->second); !plausible)
    return ResultVerdict{true, plausible.error()};
  // With the cache, the outcome is the pattern this core decoded.
  const std::string key = options_.cache ? std::move(pending->second) : std::string();
  const std::string pattern = options_.cache ? PatternOfKey(key) : result.fold_pattern();
  pending_.erase(pending);
  JobOutcome outcome{result.status(), result.status() == pb::OK ? result.fitness() : 0.0,
                     result.segments(), result.motors(), pattern};
  if (result.status() == pb::OK) {
    outcome.displacement = {result.end_center_of_mass().x() - result.start_center_of_mass().x(),
                            result.end_center_of_mass().y() - result.start_center_of_mass().y()};
  }
  const std::uint32_t t = plan_.runs[run].treatment;
  if (std::isfinite(result.compute_time_s())) generation_compute_[run] += result.compute_time_s();
  const std::string unverified_worker = origin.verified ? std::string() : origin.worker;
  if (options_.cache && result.status() != pb::INVALID_INPUT) {
    JobOutcome cached = outcome;
    cached.fold_pattern.clear();  // The key holds it.
    cache_[t].Insert(key, CachedOutcome{std::move(cached), unverified_worker});
  }
  Result<bool> recorded = Record(run, JobKey{result.key().generation(), result.key().individual()},
                                 outcome, unverified_worker);
  if (!recorded) return recorded.failure();
  return ResultVerdict{};
}

Result<bool> SweepCore::Record(std::uint32_t run, const JobKey& key, const JobOutcome& outcome,
                               const std::string& worker) {
  auto it = active_.find(run);
  if (it == active_.end()) return false;
  RunDriver& driver = it->second;
  const std::uint32_t generation = driver.generation();
  Result<bool> completed = driver.Report(key, outcome);
  if (!completed) {
    return completed.failure().Within(RunName(plan_, plan_.runs[run]) + " generation " +
                                      std::to_string(key.generation) + " individual " +
                                      std::to_string(key.individual) + ": ");
  }
  ++evaluations_;
  if (!*completed) {
    if (!worker.empty() && key.generation == generation) {
      unverified_[run][key.individual] = worker;
    }
    return false;
  }
  unverified_.erase(run);  // The generation is closed; nothing of it can be taken back.

  ++generations_done_;
  if (!best_ || driver.best_fitness() > *best_) best_ = driver.best_fitness();
  CompletedGeneration done;
  done.run = run;
  done.arena = std::make_shared<google::protobuf::Arena>();
  done.checkpoint = google::protobuf::Arena::CreateMessage<pb::RunCheckpoint>(done.arena.get());
  driver.Checkpoint(plan_.treatments[plan_.runs[run].treatment].name, plan_.runs[run].run,
                    done.checkpoint);
  const auto [lookups, hits] = generation_cache_[run];
  done.cache_lookups = lookups;
  done.cache_hits = hits;
  generation_cache_.erase(run);
  done.compute_seconds = generation_compute_[run];
  generation_compute_.erase(run);
  completed_.push_back(std::move(done));
  if (driver.finished()) {
    final_best_[run] = driver.best_fitness();
    Finished(run);
    active_.erase(it);
  }
  return true;
}

void SweepCore::Finished(std::uint32_t run) {
  ++runs_done_;
  const std::uint32_t t = plan_.runs[run].treatment;
  if (--runs_unfinished_[t] == 0) cache_[t].Release();
}

void SweepCore::Fault(const Error& error) {
  if (!fault_) fault_ = error;
}

std::vector<std::string> SweepCore::TakeNotes() { return std::exchange(notes_, {}); }

std::vector<CompletedGeneration> SweepCore::TakeCompleted() {
  std::vector<CompletedGeneration> out;
  out.swap(completed_);
  return out;
}

SweepProgress SweepCore::Progress() const {
  SweepProgress p;
  p.runs_done = runs_done_;
  p.runs_total = static_cast<std::uint32_t>(plan_.runs.size());
  for (const auto& [run, driver] : active_) p.active.emplace_back(run, driver.generation());
  p.evaluations = evaluations_;
  p.cache_hits = cache_hits_;
  for (const OutcomeCache& cache : cache_) {
    p.cache_entries += cache.size();
    p.cache_evictions += cache.evictions();
  }
  p.best_fitness = best_;
  p.generations_done = generations_done_;
  p.generations_total = static_cast<std::uint64_t>(plan_.generations) * plan_.runs.size();
  return p;
}

}  // namespace ribo
