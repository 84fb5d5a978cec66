// Wiring of a sweep: directory, lock, plan, core, dispatcher, local workers, files, progress.
#include "master/sweep/run_sweep.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <thread>
#include <zmq.hpp>

#include "common/net/curve_keys.h"
#include "master/cluster/dispatcher.h"
#include "master/cluster/endpoint_policy.h"
#include "master/cluster/local_workers.h"
#include "master/sweep/progress_line.h"
#include "master/sweep/sweep_core.h"
#include "master/sweep/sweep_dir.h"
#include "master/sweep/sweep_plan.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;

// The dispatcher's view of the core: failures to record are bugs, logged, never silent.
class CoreSource : public JobSource {
 public:
  explicit CoreSource(SweepCore& core) : core_(core) {}
  std::optional<OutgoingJob> NextJob() override { return core_.NextJob(); }
  ResultVerdict Accept(const pb::EvaluationResult& result) override {
    Result<Acceptance> accepted = core_.Accept(result);
    if (!accepted) {
      spdlog::error("{}", accepted.error());
      failed_ = true;
      return {};
    }
    std::uint64_t left_out = 0;
    if (!accepted->faulty && result.status() == pb::INVALID_INPUT &&
        invalid_log_.Allow("", LogLimiter::Clock::now(), &left_out)) {
      spdlog::warn("a worker could not evaluate run {} generation {} individual {}: {}{}",
                   result.key().run(), result.key().generation(), result.key().individual(),
                   Printable(result.reason(), 200),
                   left_out ? " (" + std::to_string(left_out) + " lines like it left out)" : "");
    }
    return {accepted->faulty, accepted->reason};
  }
  bool failed() const { return failed_; }

 private:
  SweepCore& core_;
  bool failed_ = false;
  LogLimiter invalid_log_{10, 10, std::chrono::seconds(60)};
};

void LogGeneration(const SweepPlan& plan, const CompletedGeneration& done) {
  const pb::GenerationRecord& r = *done.checkpoint->generations().rbegin();
  spdlog::info(
      "{} generation {}: best {:.4f} mean {:.4f} species {} fold collisions {:.0f}% best CPPN {} "
      "hidden {} links, {} segments | cache {}/{} hits, {:.1f} worker s",
      RunName(plan, plan.runs[done.run]), r.generation(), r.best_fitness(), r.mean_fitness(),
      r.species(), 100 * r.fold_collision_share(), r.best_hidden_nodes(), r.best_connections(),
      r.best_segments(), done.cache_hits, done.cache_lookups, done.compute_seconds);
}

// The master's keys and the allow-list, read from the files given; unset without keys.
Result<std::optional<DispatcherConfig::Curve>> LoadCurve(const SweepRunOptions& options) {
  if (options.curve_secret_file.empty() && options.authorized_keys.empty()) {
    return std::optional<DispatcherConfig::Curve>();
  }
  if (options.curve_secret_file.empty() || options.authorized_keys.empty()) {
    return Error{"--curve-secret and --authorized-keys go together"};
  }
  if (!CurveAvailable()) return Error{"this libzmq was built without CURVE"};
  Result<CurveKeyPair> server = ReadSecretKeyFile(options.curve_secret_file);
  if (!server) return Error{"--curve-secret " + server.error()};
  Result<AllowList> authorized = ReadAuthorizedKeys(options.authorized_keys);
  if (!authorized) return Error{"--authorized-keys " + authorized.error()};
  return std::optional<DispatcherConfig::Curve>(
      DispatcherConfig::Curve{std::move(server).value(), std::move(authorized).value()});
}

// Local workers under CURVE get a key pair made for this master alone, added to its allow-list
// and written under state/ (secret mode 0600); the arguments that give them their keys.
Result<std::vector<std::string>> LocalWorkerKeys(const SweepDir& dir,
                                                 DispatcherConfig::Curve& curve) {
  Result<CurveKeyPair> pair = GenerateCurveKeyPair();
  if (!pair) return Error{pair.error()};
  const std::string prefix = dir.path() + "/state/local-worker";
  if (Result<bool> written = WriteKeyPair(prefix, *pair, /*overwrite=*/true); !written) {
    return Error{written.error()};
  }
  const std::string master_key = dir.path() + "/state/master.pub";
  if (Result<bool> written = WriteFileAtomically(master_key, curve.server.public_key + " master\n");
      !written) {
    return Error{written.error()};
  }
  curve.authorized.Add(AuthorizedKey{pair->public_key, "local workers", prefix + ".pub"});
  return std::vector<std::string>{"--curve-secret", prefix + ".key", "--master-key", master_key};
}

}  // namespace

int RunSweep(const SweepRunOptions& options, const std::atomic<bool>& stop) {
  // Keys, and where the master may listen without them, before anything is written.
  Result<std::optional<DispatcherConfig::Curve>> curve = LoadCurve(options);
  if (!curve) {
    spdlog::error("{}", curve.error());
    return kSweepBadInput;
  }

  // An endpoint asked for is resolved and tried before anything is written.
  std::string asked_bind = options.bind;
  if (!asked_bind.empty()) {
    Result<std::string> resolved = ResolveBindEndpoint(asked_bind);
    if (!resolved) {
      spdlog::error("cannot listen on {}", resolved.error());
      return kSweepBadInput;
    }
    asked_bind = *resolved;
    if (const std::string refusal =
            BindRefusal(asked_bind, curve->has_value(), options.insecure_bind);
        !refusal.empty()) {
      spdlog::error("{}", refusal);
      return kSweepBadInput;
    }
    try {
      zmq::context_t probe_context(1);
      zmq::socket_t probe(probe_context, zmq::socket_type::router);
      probe.set(zmq::sockopt::linger, 0);
      probe.bind(asked_bind);
    } catch (const zmq::error_t& e) {
      spdlog::error("cannot listen on {}: {}", options.bind, e.what());
      return kSweepBadInput;
    }
  }

  // The directory and the plan.
  std::optional<SweepDir> dir;
  std::string text;
  if (options.sweep_file) {
    Result<std::string> read = ReadFile(*options.sweep_file);
    if (!read) {
      spdlog::error("{}", read.error());
      return kSweepBadInput;
    }
    text = *read;
    Result<SweepPlan> check = ParseSweep(text, *options.sweep_file);
    if (!check) {
      spdlog::error("{}", check.error());
      return kSweepBadInput;
    }
    Result<SweepDir> created = SweepDir::Create(options.dir, text);
    if (!created) {
      spdlog::error("{}", created.error());
      return kSweepBadInput;
    }
    dir.emplace(std::move(created).value());
  } else {
    Result<SweepDir> opened = SweepDir::Open(options.dir);
    if (!opened) {
      spdlog::error("{}", opened.error());
      return kSweepBadInput;
    }
    dir.emplace(std::move(opened).value());
    Result<std::string> read = dir->SweepText();
    if (!read) {
      spdlog::error("{}", read.error());
      return kSweepBadInput;
    }
    text = *read;
  }
  Result<std::uint64_t> epoch = dir->LockAndBumpEpoch();
  if (!epoch) {
    spdlog::error("{}", epoch.error());
    return kSweepBadInput;
  }
  Result<SweepPlan> plan = ParseSweep(text, dir->path() + "/sweep.txtpb");
  if (!plan) {
    spdlog::error("{}", plan.error());
    return kSweepBadInput;
  }
  Result<std::map<std::uint32_t, pb::RunCheckpoint>> checkpoints = dir->LoadCheckpoints();
  if (!checkpoints) {
    spdlog::error("{}", checkpoints.error());
    return kSweepFailed;
  }
  SweepOptions sweep_options;
  sweep_options.max_active_runs = options.max_active_runs;
  sweep_options.cache = options.cache;
  Result<SweepCore> core = SweepCore::Create(*plan, *checkpoints, sweep_options);
  if (!core) {
    spdlog::error("{}", core.error());
    return kSweepFailed;
  }
  const std::size_t resumed = checkpoints->size();
  checkpoints->clear();  // The core holds what it needs.

  // The socket: the endpoint asked for; on resume, the one used before, so that workers
  // started elsewhere find this master again.
  std::string bind = asked_bind;
  if (bind.empty() && !options.sweep_file) {
    if (Result<std::string> previous = dir->ReadEndpoint(); previous) bind = *previous;
  }
  if (bind.empty()) bind = "tcp://127.0.0.1:*";
  if (const std::string refusal = BindRefusal(bind, curve->has_value(), options.insecure_bind);
      !refusal.empty()) {
    spdlog::error("{} (the endpoint of the previous master; --bind picks another)", refusal);
    return kSweepBadInput;
  }
  if (!curve->has_value() && !IsLoopbackEndpoint(bind)) {
    spdlog::warn(
        "listening on {} without keys (--insecure-bind): any machine that reaches it can join "
        "the sweep and send it results",
        bind);
  }
  const int local = options.local_workers >= 0
                        ? options.local_workers
                        : (options.bind.empty()
                               ? static_cast<int>(std::max(1U, std::thread::hardware_concurrency()))
                               : 0);
  std::vector<std::string> local_worker_args;
  if (curve->has_value() && local > 0) {
    Result<std::vector<std::string>> args = LocalWorkerKeys(*dir, **curve);
    if (!args) {
      spdlog::error("{}", args.error());
      return kSweepFailed;
    }
    local_worker_args = std::move(args).value();
  }
  zmq::context_t context(1);
  DispatcherConfig config;
  config.sweep_id = plan->sweep_id;
  config.epoch = *epoch;
  config.heartbeat_interval_s = options.heartbeat_interval_s;
  config.job_deadline_s = options.job_deadline_s;
  if (curve->has_value()) {
    spdlog::info("CURVE on: master public key {}, {} authorized worker keys",
                 (*curve)->server.public_key, (*curve)->authorized.size());
  }
  config.curve = std::move(*curve);
  std::optional<Dispatcher> dispatcher;
  try {
    dispatcher.emplace(context, bind, config);
  } catch (const zmq::error_t& e) {
    spdlog::error("cannot listen on {}: {}", bind, e.what());
    return kSweepBadInput;
  }
  if (Result<bool> written = dir->WriteEndpoint(dispatcher->endpoint()); !written) {
    spdlog::error("{}", written.error());
    return kSweepFailed;
  }
  spdlog::info("sweep {} ({} runs of {} generations, {} treatments) epoch {}: listening on {}{}",
               plan->name.empty() ? plan->sweep_id : plan->name, plan->runs.size(),
               plan->generations, plan->treatments.size(), *epoch, dispatcher->endpoint(),
               resumed ? ", resuming " + std::to_string(resumed) + " runs" : std::string());

  Result<LocalWorkers> workers = LocalWorkers::Start(
      local, options.worker_binary.empty() ? DefaultWorkerBinary() : options.worker_binary,
      dispatcher->endpoint(), dir->path() + "/state/logs", local_worker_args);
  if (!workers) {
    spdlog::error("{}", workers.error());
    return kSweepFailed;
  }
  if (local > 0) spdlog::info("started {} local workers", local);

  CoreSource source(*core);
  ProgressLine progress(!options.quiet);
  while (!core->Done() && !stop && !source.failed()) {
    dispatcher->Poll(std::chrono::milliseconds(100), source);
    for (const CompletedGeneration& done : core->TakeCompleted()) {
      if (Result<bool> written = dir->WriteGeneration(*plan, done.run, *done.checkpoint);
          !written) {
        spdlog::error("{}", written.error());
        return kSweepFailed;
      }
      LogGeneration(*plan, done);
    }
    workers->Reap();
    progress.Update(core->Progress(), dispatcher->workers());
  }
  progress.Finish();
  const DispatcherCounters& c = dispatcher->counters();
  spdlog::info(
      "jobs sent {}, results {}, resent {}, stale {}, duplicates {}, unsolicited {}, faulty {}, "
      "deadlines missed {}, malformed {}, refused {}, keys refused {}, workers lost {}, cache hits "
      "{}, log lines left out {}",
      c.jobs_sent, c.results, c.resent, c.stale, c.duplicates, c.unsolicited, c.faulty,
      c.deadlines_missed, c.malformed, c.refused, c.keys_refused, c.workers_lost,
      core->Progress().cache_hits, c.log_lines_suppressed);
  if (source.failed()) return kSweepFailed;
  if (!core->Done()) {
    spdlog::warn("stopped; `ribo-master resume {}` continues the sweep", dir->path());
    return kSweepStopped;
  }
  if (Result<bool> written = dir->WriteSummary(*plan, core->final_best()); !written) {
    spdlog::error("{}", written.error());
    return kSweepFailed;
  }
  dispatcher->SayGoodbye();
  // Give the goodbyes a moment to leave, and local workers time to exit by themselves.
  for (int i = 0; i < 5; ++i) dispatcher->Poll(std::chrono::milliseconds(20), source);
  workers->Wait(2.0);
  spdlog::info("sweep done: {}/summary.csv", dir->path());
  return kSweepDone;
}

}  // namespace ribo
