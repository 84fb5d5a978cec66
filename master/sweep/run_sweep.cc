// Wiring of a sweep: directory, lock, plan, core, dispatcher, local workers, files, progress.
#include "master/sweep/run_sweep.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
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
  ResultVerdict Check(const pb::EvaluationResult& result) override { return core_.Check(result); }
  void Quarantined(const std::string& worker) override { core_.Quarantine(worker); }
  ResultVerdict Accept(const pb::EvaluationResult& result, const ResultOrigin& origin) override {
    Result<ResultVerdict> accepted = core_.Accept(result, origin);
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
    return *accepted;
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
  if (!server) return server.failure().Within("--curve-secret ");
  Result<AllowList> authorized = ReadAuthorizedKeys(options.authorized_keys);
  if (!authorized) return authorized.failure().Within("--authorized-keys ");
  return std::optional<DispatcherConfig::Curve>(
      DispatcherConfig::Curve{std::move(server).value(), std::move(authorized).value()});
}

// The keys and the endpoint asked for, checked (resolved, allowed, bindable) before anything is
// written.
struct Listening {
  std::optional<DispatcherConfig::Curve> curve;
  std::string asked_bind;  // Resolved; empty when none was asked for.
};

Result<Listening> CheckListening(const SweepRunOptions& options) {
  Result<std::optional<DispatcherConfig::Curve>> curve = LoadCurve(options);
  if (!curve) return curve.failure();
  Listening listening{std::move(curve).value(), {}};
  if (options.bind.empty()) return listening;
  Result<std::string> resolved = ResolveBindEndpoint(options.bind);
  if (!resolved) return resolved.failure().Within("cannot listen on ");
  listening.asked_bind = *resolved;
  if (std::string refusal =
          BindRefusal(listening.asked_bind, listening.curve.has_value(), options.insecure_bind);
      !refusal.empty()) {
    return Error{std::move(refusal)};
  }
  try {
    zmq::context_t probe_context(1);
    zmq::socket_t probe(probe_context, zmq::socket_type::router);
    probe.set(zmq::sockopt::linger, 0);
    probe.bind(listening.asked_bind);
  } catch (const zmq::error_t& e) {
    return Error{"cannot listen on " + options.bind + ": " + e.what()};
  }
  return listening;
}

// The sweep directory (created for `run`, opened for `resume`), locked, with its plan and the
// checkpoints of what was done before.
struct OpenedSweep {
  SweepDir dir;
  std::uint64_t epoch = 0;
  SweepPlan plan;
  std::map<std::uint32_t, pb::RunCheckpoint> checkpoints;
};

// For `run`, the sweep file read and checked, then the directory created with it (so that a
// bad file leaves nothing behind); for `resume`, the directory and the sweep file in it.
Result<std::pair<SweepDir, std::string>> CreateOrOpen(const SweepRunOptions& options) {
  if (!options.sweep_file) {
    Result<SweepDir> dir = SweepDir::Open(options.dir);
    if (!dir) return dir.failure();
    Result<std::string> text = dir->SweepText();
    if (!text) return text.failure();
    return std::make_pair(std::move(dir).value(), std::move(text).value());
  }
  Result<std::string> text = ReadFile(*options.sweep_file);
  if (!text) return text.failure();
  if (Result<SweepPlan> check = ParseSweep(*text, *options.sweep_file); !check) {
    return check.failure();
  }
  Result<SweepDir> dir = SweepDir::Create(options.dir, *text);
  if (!dir) return dir.failure();
  return std::make_pair(std::move(dir).value(), std::move(text).value());
}

// Raises the sweep's generations in DIR/sweep.txtpb (under the directory's lock) and removes the
// summary, which the extended sweep writes again when it is done; returns the new text.
Result<std::string> ExtendGenerations(const SweepDir& dir, const std::string& text,
                                      std::uint32_t generations) {
  const std::string source = dir.path() + "/sweep.txtpb";
  Result<SweepPlan> plan = ParseSweep(text, source);
  if (!plan) return plan.failure();
  if (generations < plan->generations) {
    return Error{"--generations " + std::to_string(generations) + ": the sweep has " +
                 std::to_string(plan->generations) + "; a sweep can be extended, not cut"};
  }
  if (generations == plan->generations) return text;
  Result<std::string> extended = WithGenerations(text, source, generations);
  if (!extended) return extended.failure();
  if (Status written = WriteFileAtomically(source, *extended); !written) return written.failure();
  std::error_code error;
  std::filesystem::remove(dir.path() + "/summary.csv", error);
  if (error) return Failure(dir.path() + "/summary.csv: cannot remove: " + error.message());
  spdlog::info("extending {} from {} to {} generations", dir.path(), plan->generations,
               generations);
  return extended;
}

Result<OpenedSweep> OpenSweep(const SweepRunOptions& options) {
  Result<std::pair<SweepDir, std::string>> opened = CreateOrOpen(options);
  if (!opened) return opened.failure();
  auto& [dir, text] = *opened;
  Result<std::uint64_t> epoch = dir.LockAndBumpEpoch();
  if (!epoch) return epoch.failure();
  if (options.extend_generations) {
    Result<std::string> extended = ExtendGenerations(dir, text, *options.extend_generations);
    if (!extended) return extended.failure();
    text = std::move(extended).value();
  }
  Result<SweepPlan> plan = ParseSweep(text, dir.path() + "/sweep.txtpb");
  if (!plan) return plan.failure();
  Result<std::map<std::uint32_t, pb::RunCheckpoint>> checkpoints = dir.LoadCheckpoints();
  if (!checkpoints) return checkpoints.failure();
  return OpenedSweep{std::move(dir), *epoch, std::move(plan).value(),
                     std::move(checkpoints).value()};
}

// The endpoint asked for; on resume, the one used before, so that workers started elsewhere
// find this master again; otherwise any free port on loopback.
Result<std::string> ChooseEndpoint(const SweepRunOptions& options, const Listening& listening,
                                   const SweepDir& dir) {
  std::string bind = listening.asked_bind;
  if (bind.empty() && !options.sweep_file) {
    if (Result<std::string> previous = dir.ReadEndpoint(); previous) bind = *previous;
  }
  if (bind.empty()) bind = "tcp://127.0.0.1:*";
  if (const std::string refusal =
          BindRefusal(bind, listening.curve.has_value(), options.insecure_bind);
      !refusal.empty()) {
    return Error{refusal + " (the endpoint of the previous master; --bind picks another)"};
  }
  if (!listening.curve.has_value() && !IsLoopbackEndpoint(bind)) {
    spdlog::warn(
        "listening on {} without keys (--insecure-bind): any machine that reaches it can join "
        "the sweep and send it results",
        bind);
  }
  return bind;
}

// Local workers asked for; by default one per core without --bind and none with it.
int LocalWorkerCount(const SweepRunOptions& options) {
  if (options.local_workers >= 0) return options.local_workers;
  if (!options.bind.empty()) return 0;
  return static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
}

// Decoding threads asked for; by default the cores the master's loop and its local workers
// leave free.
std::size_t DecodeThreads(const SweepRunOptions& options) {
  if (options.decode_threads >= 0) return static_cast<std::size_t>(options.decode_threads);
  const int cores = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  return static_cast<std::size_t>(std::max(0, cores - 1 - LocalWorkerCount(options)));
}

// Local workers under CURVE get a key pair made for this master alone, added to its allow-list
// and written under state/ (secret mode 0600); the arguments that give them their keys.
Result<std::vector<std::string>> LocalWorkerKeys(const SweepDir& dir,
                                                 DispatcherConfig::Curve& curve) {
  Result<CurveKeyPair> pair = GenerateCurveKeyPair();
  if (!pair) return Failure(pair.error());
  const std::string prefix = dir.path() + "/state/local-worker";
  if (Status written = WriteKeyPair(prefix, *pair, /*overwrite=*/true); !written) {
    return written.failure();
  }
  const std::string master_key = dir.path() + "/state/master.pub";
  if (Status written = WriteFileAtomically(master_key, curve.server.public_key + " master\n");
      !written) {
    return written.failure();
  }
  curve.authorized.Add(AuthorizedKey{pair->public_key, "local workers", prefix + ".pub"});
  return std::vector<std::string>{"--curve-secret", prefix + ".key", "--master-key", master_key};
}

// What the progress line says of jobs to verify that wait for more workers; empty when none do.
std::string WaitNote(const VerificationWait& wait) {
  if (wait.jobs == 0) return {};
  return std::to_string(wait.jobs) + " jobs to verify wait for " +
         std::to_string(wait.more_workers) + " more workers";
}

// Results in, jobs out, generations written, until the sweep is done, stopped, or fails.
Status Drive(SweepCore& core, Dispatcher& dispatcher, LocalWorkers& workers,
             const OpenedSweep& sweep, bool quiet, const std::atomic<bool>& stop) {
  CoreSource source(core);
  ProgressLine progress(!quiet);
  LogLimiter notes_log{10, 10, std::chrono::seconds(60)};
  while (!core.Done() && !stop && !source.failed()) {
    dispatcher.Poll(std::chrono::milliseconds(100), source);
    if (core.fault()) return *core.fault();
    for (const std::string& note : core.TakeNotes()) {
      std::uint64_t left_out = 0;
      if (notes_log.Allow("", LogLimiter::Clock::now(), &left_out)) {
        spdlog::warn("{}{}", note,
                     left_out ? " (" + std::to_string(left_out) + " lines like it left out)" : "");
      }
    }
    for (const CompletedGeneration& done : core.TakeCompleted()) {
      if (Status written = sweep.dir.WriteGeneration(sweep.plan, done.run, *done.checkpoint);
          !written) {
        return written;
      }
      LogGeneration(sweep.plan, done);
    }
    workers.Reap();
    progress.Update(core.Progress(), dispatcher.workers(),
                    WaitNote(dispatcher.verification_wait()));
  }
  progress.Finish();
  const DispatcherCounters& c = dispatcher.counters();
  spdlog::info(
      "jobs sent {}, results {}, resent {}, stale {}, duplicates {}, unsolicited {}, faulty {}, "
      "deadlines missed {}, malformed {}, refused {}, keys refused {}, workers lost {}, cache hits "
      "{} (entries {}, evicted {}), verified {}, disagreements {}, quarantined {}, outcomes taken "
      "back {}, backups {} (won {}), log lines left out {}",
      c.jobs_sent, c.results, c.resent, c.stale, c.duplicates, c.unsolicited, c.faulty,
      c.deadlines_missed, c.malformed, c.refused, c.keys_refused, c.workers_lost,
      core.Progress().cache_hits, core.Progress().cache_entries, core.Progress().cache_evictions,
      c.verified, c.disagreements, c.quarantined, core.retracted(), c.backups, c.backups_won,
      c.log_lines_suppressed);
  // The core's own error was logged as it happened (CoreSource).
  if (source.failed()) return Failure("the sweep could not record a result; see above");
  return Status::Ok();
}

// Goodbyes to the workers, a moment for them to leave, and local workers time to exit.
void SayGoodbye(Dispatcher& dispatcher, SweepCore& core, LocalWorkers& workers) {
  CoreSource source(core);
  dispatcher.SayGoodbye();
  for (int i = 0; i < 5; ++i) dispatcher.Poll(std::chrono::milliseconds(20), source);
  workers.Wait(2.0);
}

}  // namespace

// Verification needs two workers: with local workers alone, fewer can never answer a marked job.
Status CheckVerificationWorkers(const SweepRunOptions& options) {
  if (options.verify_share <= 0.0 || !options.bind.empty()) return Status::Ok();
  const int local = LocalWorkerCount(options);
  if (local >= 2) return Status::Ok();
  return Error{
      "--verify-share " + fmt::format("{:g}", options.verify_share) +
      " needs at least 2 workers (a marked job counts when two agree), and --local-workers " +
      std::to_string(local) + " starts " + std::to_string(local) +
      " with no --bind for others to join"};
}

Result<SweepEnd> RunSweep(const SweepRunOptions& options, const std::atomic<bool>& stop) {
  if (Status enough = CheckVerificationWorkers(options); !enough) return enough.failure();
  Result<Listening> listening = CheckListening(options);
  if (!listening) return listening.failure();
  Result<OpenedSweep> sweep = OpenSweep(options);
  if (!sweep) return sweep.failure();
  SweepOptions sweep_options;
  sweep_options.max_active_runs = options.max_active_runs;
  sweep_options.cache = options.cache;
  sweep_options.verify_share = options.verify_share;
  sweep_options.cache_capacity = options.cache_entries;
  sweep_options.decode_threads = DecodeThreads(options);
  Result<SweepCore> core = SweepCore::Create(sweep->plan, sweep->checkpoints, sweep_options);
  if (!core) return Failure(core.error());
  const std::size_t resumed = sweep->checkpoints.size();
  sweep->checkpoints.clear();  // The core holds what it needs.

  Result<std::string> bind = ChooseEndpoint(options, *listening, sweep->dir);
  if (!bind) return bind.failure();
  const int local = LocalWorkerCount(options);
  std::vector<std::string> local_worker_args;
  if (listening->curve.has_value() && local > 0) {
    Result<std::vector<std::string>> args = LocalWorkerKeys(sweep->dir, *listening->curve);
    if (!args) return args.failure();
    local_worker_args = std::move(args).value();
  }
  zmq::context_t context(1);
  DispatcherConfig config;
  config.sweep_id = sweep->plan.sweep_id;
  config.epoch = sweep->epoch;
  config.heartbeat_interval_s = options.heartbeat_interval_s;
  config.job_deadline_s = options.job_deadline_s;
  config.backup_after = options.backup_after;
  if (listening->curve.has_value()) {
    spdlog::info("CURVE on: master public key {}, {} authorized worker keys",
                 listening->curve->server.public_key, listening->curve->authorized.size());
  }
  config.curve = std::move(listening->curve);
  std::optional<Dispatcher> dispatcher;
  try {
    dispatcher.emplace(context, *bind, config);
  } catch (const zmq::error_t& e) {
    return Error{"cannot listen on " + *bind + ": " + e.what()};
  }
  if (Status written = sweep->dir.WriteEndpoint(dispatcher->endpoint()); !written) {
    return written.failure();
  }
  const SweepPlan& plan = sweep->plan;
  spdlog::info("sweep {} ({} runs of {} generations, {} treatments) epoch {}: listening on {}{}",
               plan.name.empty() ? plan.sweep_id : plan.name, plan.runs.size(), plan.generations,
               plan.treatments.size(), sweep->epoch, dispatcher->endpoint(),
               resumed ? ", resuming " + std::to_string(resumed) + " runs" : std::string());

  Result<LocalWorkers> workers = LocalWorkers::Start(
      local, options.worker_binary.empty() ? DefaultWorkerBinary() : options.worker_binary,
      dispatcher->endpoint(), sweep->dir.path() + "/state/logs", local_worker_args);
  if (!workers) return workers.failure();
  if (local > 0) spdlog::info("started {} local workers", local);

  if (Status driven = Drive(*core, *dispatcher, *workers, *sweep, options.quiet, stop); !driven) {
    return driven.failure();
  }
  if (!core->Done()) {
    spdlog::warn("stopped; `ribo-master resume {}` continues the sweep", sweep->dir.path());
    return SweepEnd::kStopped;
  }
  if (Status written = sweep->dir.WriteSummary(plan, core->final_best()); !written) {
    return written.failure();
  }
  SayGoodbye(*dispatcher, *core, *workers);
  spdlog::info("sweep done: {}/summary.csv", sweep->dir.path());
  return SweepEnd::kDone;
}

}  // namespace ribo
