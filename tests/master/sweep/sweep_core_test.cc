// The sweep's job source, driven in-process: completion, cache transparency, order
// independence, and resumption from checkpoints.
#include "master/sweep/sweep_core.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "common/util/rng.h"
#include "worker/job/evaluate_job.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;

constexpr char kSweep[] = R"(
generations: 3
runs_per_treatment: 2
defaults { simulation { steps: 60 } neat { population_size: 8 } }
treatment { name: "a" ribbon { segments: 60 motor_spacing: 10 } }
treatment { name: "b" ribbon { variable { } motor_spacing: 30 } }
treatment { name: "c" ribbon { segments: 60 motor_spacing: 15 }
            simulation { controller: CPPN_PHASE } runs: 1 }
)";

SweepPlan Plan() {
  Result<SweepPlan> plan = ParseSweep(kSweep, "test");
  EXPECT_TRUE(plan.ok()) << plan.error();
  return plan.ok() ? *plan : SweepPlan{};
}

// Runs the sweep to the end, evaluating `batch` jobs at a time in an order drawn from
// `shuffle_seed` (0: in order). Returns the final checkpoint of every run, serialised.
std::map<std::uint32_t, std::string> RunToEnd(
    const SweepPlan& plan, SweepOptions options, std::uint64_t shuffle_seed,
    const std::map<std::uint32_t, pb::RunCheckpoint>& from = {},
    std::map<std::uint32_t, pb::RunCheckpoint>* stop_after_generations = nullptr,
    std::uint64_t stop_at = 0, const std::function<void(pb::EvaluationResult&)>& lie = nullptr) {
  Result<SweepCore> created = SweepCore::Create(plan, from, options);
  EXPECT_TRUE(created.ok()) << created.error();
  SweepCore& core = created.value();
  Rng rng(shuffle_seed);
  std::map<std::uint32_t, std::string> last;
  std::uint64_t generations = 0;
  while (!core.Done()) {
    std::vector<pb::EvaluationJob> jobs;
    while (auto job = core.NextJob()) {
      jobs.emplace_back();
      EXPECT_TRUE(jobs.back().ParseFromString(job->job));
      EXPECT_EQ(jobs.back().key().individual(), job->individual);
    }
    if (jobs.empty()) {
      ADD_FAILURE() << "no job to do but the sweep is not done";
      break;
    }
    if (shuffle_seed != 0) {
      for (std::size_t i = jobs.size(); i > 1; --i) std::swap(jobs[i - 1], jobs[rng.Below(i)]);
    }
    for (const pb::EvaluationJob& job : jobs) {
      const pb::EvaluationResult truth = EvaluateJob(job);
      if (lie) {
        // Every job is first answered impossibly: refused, and the job stays open.
        pb::EvaluationResult false_result = truth;
        lie(false_result);
        Result<ResultVerdict> refused = core.Accept(false_result);
        EXPECT_TRUE(refused.ok() && refused->faulty) << false_result.ShortDebugString();
      }
      Result<ResultVerdict> accepted = core.Accept(truth);
      EXPECT_TRUE(accepted.ok() && !accepted->faulty) << (accepted.ok() ? accepted->reason : "");
      for (CompletedGeneration& done : core.TakeCompleted()) {
        last[done.run] = done.checkpoint->SerializeAsString();
        if (stop_after_generations) (*stop_after_generations)[done.run] = *done.checkpoint;
        if (stop_after_generations && ++generations == stop_at) return last;
      }
    }
  }
  return last;
}

TEST(SweepCore, RunsEveryRunToItsLastGeneration) {
  const SweepPlan plan = Plan();
  Result<SweepCore> core = SweepCore::Create(plan, {}, SweepOptions{});
  ASSERT_TRUE(core.ok()) << core.error();
  const auto last = RunToEnd(plan, SweepOptions{}, 0);
  ASSERT_EQ(last.size(), 5u);
  for (const auto& [run, bytes] : last) {
    pb::RunCheckpoint checkpoint;
    ASSERT_TRUE(checkpoint.ParseFromString(bytes));
    EXPECT_TRUE(checkpoint.finished());
    EXPECT_EQ(checkpoint.generations_size(), 3);
    EXPECT_EQ(checkpoint.generations(2).evaluations(), 24u);
    EXPECT_TRUE(checkpoint.has_best_genome());
    EXPECT_EQ(checkpoint.treatment(), run < 2 ? "a" : run < 4 ? "b" : "c");
  }
}

TEST(SweepCore, CacheAndResultOrderDoNotChangeTheOutcome) {
  const SweepPlan plan = Plan();
  SweepOptions no_cache;
  no_cache.cache = false;
  const auto reference = RunToEnd(plan, SweepOptions{}, 0);
  EXPECT_EQ(RunToEnd(plan, no_cache, 0), reference);
  EXPECT_EQ(RunToEnd(plan, SweepOptions{}, 12345), reference);
  SweepOptions one_at_a_time;
  one_at_a_time.max_active_runs = 1;
  EXPECT_EQ(RunToEnd(plan, one_at_a_time, 99), reference);
  // A cache that must evict at every other pattern, and decoding on threads.
  SweepOptions small_cache;
  small_cache.cache_capacity = 3;
  small_cache.decode_threads = 2;
  EXPECT_EQ(RunToEnd(plan, small_cache, 42), reference);
}

TEST(SweepCore, ResumingFromCheckpointsGivesTheSameSweep) {
  const SweepPlan plan = Plan();
  const auto reference = RunToEnd(plan, SweepOptions{}, 0);
  std::map<std::uint32_t, pb::RunCheckpoint> saved;
  (void)RunToEnd(plan, SweepOptions{}, 7, {}, &saved, 5);  // Stop after 5 generations in all.
  ASSERT_FALSE(saved.empty());
  auto resumed = RunToEnd(plan, SweepOptions{}, 3, saved);
  // Runs that finished before the stop are not re-run; take their saved final state.
  for (const auto& [run, checkpoint] : saved) {
    if (checkpoint.finished()) resumed[run] = checkpoint.SerializeAsString();
  }
  EXPECT_EQ(resumed, reference);
}

// The search modes beyond the paper on a ribbon whose designs often collide.
constexpr char kSearchSweep[] = R"(
generations: 4
runs_per_treatment: 1
defaults { simulation { steps: 60 } neat { population_size: 10 } ribbon { segments: 60
           motor_spacing: 10 } }
treatment { name: "novelty" neat { search: NOVELTY graded_rejection: true
                                   novelty { initial_threshold_m: 0.5 } } }
treatment { name: "grid" neat { search: MAP_ELITES map_elites { fold_bins: 5 } } }
treatment { name: "graded" neat { graded_rejection: true } }
)";

TEST(SweepCore, SearchModesGiveTheSameSweepWhateverTheCacheOrderOrStops) {
  Result<SweepPlan> plan = ParseSweep(kSearchSweep, "test");
  ASSERT_TRUE(plan.ok()) << plan.error();
  const auto reference = RunToEnd(*plan, SweepOptions{}, 0);
  ASSERT_EQ(reference.size(), 3u);
  SweepOptions no_cache;
  no_cache.cache = false;
  EXPECT_EQ(RunToEnd(*plan, no_cache, 77), reference);
  std::map<std::uint32_t, pb::RunCheckpoint> saved;
  (void)RunToEnd(*plan, SweepOptions{}, 8, {}, &saved, 5);
  auto resumed = RunToEnd(*plan, SweepOptions{}, 9, saved);
  for (const auto& [run, checkpoint] : saved) {
    if (checkpoint.finished()) resumed[run] = checkpoint.SerializeAsString();
  }
  EXPECT_EQ(resumed, reference);

  pb::RunCheckpoint novelty, grid;
  ASSERT_TRUE(novelty.ParseFromString(reference.at(0)));
  ASSERT_TRUE(grid.ParseFromString(reference.at(1)));
  EXPECT_GT(novelty.neat().novelty_archive_size(), 0);
  EXPECT_EQ(novelty.neat().novelty_archive(0).behaviour_size(), 8);
  EXPECT_EQ(novelty.generations(3).archive_size(),
            static_cast<std::uint32_t>(novelty.neat().novelty_archive_size()));
  EXPECT_GT(grid.neat().elites_size(), 1);
  EXPECT_EQ(grid.generations(3).archive_size(),
            static_cast<std::uint32_t>(grid.neat().elites_size()));
  EXPECT_DOUBLE_EQ(grid.generations(3).coverage(), grid.neat().elites_size() / 50.0);
  EXPECT_TRUE(grid.generations(3).has_qd_score());
}

TEST(SweepCore, ImpossibleResultsAreRefusedAndTheOutcomeIsThatOfHonestWorkers) {
  const SweepPlan plan = Plan();
  const auto reference = RunToEnd(plan, SweepOptions{}, 0);
  SweepOptions no_cache;
  no_cache.cache = false;
  const std::vector<std::function<void(pb::EvaluationResult&)>> lies = {
      [](pb::EvaluationResult& r) {
        r.set_status(pb::OK);
        r.set_fitness(std::numeric_limits<double>::quiet_NaN());
      },
      [](pb::EvaluationResult& r) {
        r.set_status(pb::OK);
        r.set_fitness(1e9);
      },
      [](pb::EvaluationResult& r) { r.set_segments(r.segments() + 30); },
      [](pb::EvaluationResult& r) { r.set_motors(r.motors() + 1); },
      [](pb::EvaluationResult& r) { r.set_status(static_cast<pb::EvaluationStatus>(99)); },
      [](pb::EvaluationResult& r) { r.set_fold_pattern("U" + r.fold_pattern().substr(1)); },
  };
  for (std::size_t i = 0; i < lies.size(); ++i) {
    EXPECT_EQ(RunToEnd(plan, SweepOptions{}, 5, {}, nullptr, 0, lies[i]), reference) << i;
  }
  // Without the cache the master never decoded the pattern, but a malformed one is still caught.
  EXPECT_EQ(RunToEnd(plan, no_cache, 5, {}, nullptr, 0, lies[5]), reference);
}

TEST(SweepCore, TheCacheHoldsThePatternTheMasterDecodedNotTheOneAResultNames) {
  const SweepPlan plan = Plan();
  Result<SweepCore> core = SweepCore::Create(plan, {}, SweepOptions{});
  ASSERT_TRUE(core.ok());
  auto job = core->NextJob();
  ASSERT_TRUE(job);
  pb::EvaluationJob message;
  ASSERT_TRUE(message.ParseFromString(job->job));
  pb::EvaluationResult lie = EvaluateJob(message);
  lie.set_fold_pattern(std::string(lie.fold_pattern().size(), '.'));
  if (lie.fold_pattern() == message.fold_pattern())
    lie.set_fold_pattern("...U" + lie.fold_pattern().substr(4));
  Result<ResultVerdict> refused = core->Accept(lie);
  ASSERT_TRUE(refused.ok());
  EXPECT_TRUE(refused->faulty);
  EXPECT_EQ(refused->reason, "a fold pattern other than the job's");
}

// Every job the core has ready, parsed.
std::vector<pb::EvaluationJob> TakeAll(SweepCore& core, std::vector<bool>* verify = nullptr) {
  std::vector<pb::EvaluationJob> jobs;
  while (auto job = core.NextJob()) {
    jobs.emplace_back();
    EXPECT_TRUE(jobs.back().ParseFromString(job->job));
    if (verify) verify->push_back(job->verify);
  }
  return jobs;
}

TEST(SweepCore, TheJobsToVerifyAreChosenByTheRunsSeedsAndChangeNothingElse) {
  const SweepPlan plan = Plan();
  const auto reference = RunToEnd(plan, SweepOptions{}, 0);
  for (const double share : {0.0, 0.5, 1.0}) {
    SweepOptions options;
    options.verify_share = share;
    std::vector<bool> first;
    std::vector<bool> second;
    Result<SweepCore> a = SweepCore::Create(plan, {}, options);
    Result<SweepCore> b = SweepCore::Create(plan, {}, options);
    ASSERT_TRUE(a.ok() && b.ok());
    (void)TakeAll(*a, &first);
    (void)TakeAll(*b, &second);
    EXPECT_EQ(first, second) << share;  // The same jobs, whatever else happens.
    const auto marked = static_cast<double>(std::count(first.begin(), first.end(), true));
    ASSERT_FALSE(first.empty());
    if (share == 0.0) {
      EXPECT_EQ(marked, 0.0);
    }
    if (share == 1.0) {
      EXPECT_EQ(marked, static_cast<double>(first.size()));
    }
    if (share == 0.5) {
      EXPECT_GT(marked, 0.2 * static_cast<double>(first.size()));
      EXPECT_LT(marked, 0.8 * static_cast<double>(first.size()));
    }
    EXPECT_EQ(RunToEnd(plan, options, 0), reference) << share;
  }
}

// A worker answers half the jobs of the first generations with plausible lies (a fitness a
// little off) before it is found out; quarantined, its outcomes and the cache entries they
// made are taken back, the jobs evaluated again, and the sweep is the honest one.
TEST(SweepCore, AQuarantinedWorkersOpenOutcomesAreTakenBackAndTheSweepIsTheHonestOne) {
  const SweepPlan plan = Plan();
  const auto reference = RunToEnd(plan, SweepOptions{}, 0);
  Result<SweepCore> created = SweepCore::Create(plan, {}, SweepOptions{});
  ASSERT_TRUE(created.ok());
  SweepCore& core = created.value();
  std::map<std::uint32_t, std::string> last;
  const auto collect = [&] {
    for (CompletedGeneration& done : core.TakeCompleted()) {
      last[done.run] = done.checkpoint->SerializeAsString();
    }
  };
  std::vector<pb::EvaluationJob> jobs = TakeAll(core);
  std::map<std::uint32_t, std::size_t> last_of_run;
  for (std::size_t i = 0; i < jobs.size(); ++i) last_of_run[jobs[i].key().run()] = i;
  std::vector<pb::EvaluationJob> held;  // One per run, so that no generation completes.
  std::uint64_t lies = 0;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (last_of_run[jobs[i].key().run()] == i) {
      held.push_back(jobs[i]);
      continue;
    }
    pb::EvaluationResult result = EvaluateJob(jobs[i]);
    const bool lie = i % 2 == 0;
    if (lie) {
      result.set_status(pb::OK);
      result.set_fitness(result.fitness() + 0.25);
      ++lies;
    }
    Result<ResultVerdict> accepted =
        core.Accept(result, ResultOrigin{lie ? "liar" : "honest", false});
    ASSERT_TRUE(accepted.ok() && !accepted->faulty);
  }
  collect();
  ASSERT_TRUE(last.empty());
  ASSERT_GT(lies, 0u);
  core.Quarantine("liar");
  EXPECT_EQ(core.retracted(), lies);
  core.Quarantine("liar");  // Once is enough; nothing more to take back.
  EXPECT_EQ(core.retracted(), lies);
  // Each comes back, unless an honest worker's outcome for the same pattern is in the cache.
  std::vector<pb::EvaluationJob> again = TakeAll(core);
  EXPECT_LE(again.size(), lies);
  again.insert(again.end(), held.begin(), held.end());
  while (!again.empty()) {
    for (const pb::EvaluationJob& job : again) {
      Result<ResultVerdict> accepted = core.Accept(EvaluateJob(job), ResultOrigin{"honest", false});
      ASSERT_TRUE(accepted.ok() && !accepted->faulty);
      collect();
    }
    again = TakeAll(core);
  }
  EXPECT_TRUE(core.Done());
  EXPECT_EQ(last, reference);
}

TEST(SweepCore, ProgressCountsRunsAndGenerations) {
  const SweepPlan plan = Plan();
  Result<SweepCore> core = SweepCore::Create(plan, {}, SweepOptions{});
  ASSERT_TRUE(core.ok());
  SweepProgress p = core->Progress();
  EXPECT_EQ(p.runs_total, 5u);
  EXPECT_EQ(p.generations_total, 15u);
  EXPECT_FALSE(p.best_fitness.has_value());
  while (auto job = core->NextJob()) {
    pb::EvaluationJob message;
    ASSERT_TRUE(message.ParseFromString(job->job));
    ASSERT_TRUE(core->Accept(EvaluateJob(message)).ok());
  }
  p = core->Progress();
  EXPECT_GE(p.generations_done, 1u);
  EXPECT_TRUE(p.best_fitness.has_value());
}

TEST(SweepCore, ATreatmentsCacheIsReleasedWhenItsLastRunFinishes) {
  const SweepPlan plan = Plan();
  SweepOptions one_at_a_time;  // Runs in plan order: a0, a1, b0, b1, c0.
  one_at_a_time.max_active_runs = 1;
  Result<SweepCore> core = SweepCore::Create(plan, {}, one_at_a_time);
  ASSERT_TRUE(core.ok()) << core.error();
  std::uint64_t most_entries = 0;
  bool a_finished = false;
  while (!core->Done()) {
    std::vector<pb::EvaluationJob> jobs;
    while (auto job = core->NextJob()) {
      jobs.emplace_back();
      ASSERT_TRUE(jobs.back().ParseFromString(job->job));
    }
    ASSERT_FALSE(jobs.empty());
    for (const pb::EvaluationJob& job : jobs) {
      ASSERT_TRUE(core->Accept(EvaluateJob(job)).ok());
      most_entries = std::max(most_entries, core->Progress().cache_entries);
      for (const CompletedGeneration& done : core->TakeCompleted()) {
        if (done.run != 1 || !done.checkpoint->finished()) continue;
        // Treatment a's last run: only a's patterns were cached, and none is left.
        a_finished = true;
        EXPECT_EQ(core->Progress().cache_entries, 0u);
      }
    }
  }
  EXPECT_TRUE(a_finished);
  EXPECT_GT(most_entries, 0u);
  EXPECT_EQ(core->Progress().cache_entries, 0u);
}

}  // namespace
}  // namespace ribo
