// Wiring of a sweep: directory, lock, plan, core, dispatcher, local workers, files, progress.
#include "master/sweep/run_sweep.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <mutex>
#include <thread>
#include <zmq.hpp>

#include "common/net/endpoint_policy.h"
#include "common/ops/status_server.h"
#include "common/proto/message_io.h"
#include "common/util/log_limiter.h"
#include "master/cluster/dispatcher.h"
#include "master/sweep/dashboard_page.h"
#include "master/sweep/progress_line.h"
#include "master/sweep/sweep_core.h"
#include "master/sweep/sweep_database.h"
#include "master/sweep/sweep_dir.h"
#include "master/sweep/sweep_history.h"
#include "master/sweep/sweep_metrics.h"
#include "master/sweep/sweep_plan.h"
#include "master/sweep/sweep_summary.h"
#include "master/sweep/worker_service.h"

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
                   Printable(result.reason(), 200), LeftOutNote(left_out));
    }
    return *accepted;
  }
  bool failed() const { return failed_; }

 private:
  SweepCore& core_;
  bool failed_ = false;
  LogLimiter invalid_log_{10, 10, std::chrono::seconds(60)};
};

// A line a run-generation, through the logger kGenerationLogger names when there is one (the
// command line's choice of where they go), else the default.
void LogGeneration(const SweepPlan& plan, const CompletedGeneration& done) {
  const pb::GenerationRecord& r = *done.checkpoint->generations().rbegin();
  const std::shared_ptr<spdlog::logger> named = spdlog::get(kGenerationLogger);
  spdlog::logger& logger = named ? *named : *spdlog::default_logger();
  logger.info(
      "{} generation {}: best {:.4f} mean {:.4f} species {} fold collisions {:.0f}% best CPPN {} "
      "hidden {} links, {} segments | cache {}/{} hits, {:.1f} worker s",
      RunName(plan, plan.runs[done.run]), r.generation(), r.best_fitness(), r.mean_fitness(),
      r.species(), 100 * r.fold_collision_share(), r.best_hidden_nodes(), r.best_connections(),
      r.best_segments(), done.cache_hits, done.cache_lookups, done.compute_seconds);
}

// The dashboard's JSON, rendered by the loop and read by the server's threads.
class LiveJson {
 public:
  // `last`: the sweep's final view, which a page should see before the master exits.
  void Set(std::string json, bool last) {
    const std::lock_guard lock(mutex_);
    json_ = std::move(json);
    last_ = last;
  }
  std::string Get() {
    const std::lock_guard lock(mutex_);
    if (last_) last_served_ = true;
    return json_;
  }
  bool LastServed() {
    const std::lock_guard lock(mutex_);
    return last_served_;
  }

 private:
  std::mutex mutex_;
  std::string json_ = "{}";  // No treatments yet: the page says the sweep is loading.
  bool last_ = false;
  bool last_served_ = false;
};

// A page polls each second; the master waits this long for one to fetch the sweep's end.
constexpr auto kDashboardLastView = std::chrono::seconds(5);

// What --metrics-bind serves: the sweep's metrics, the dashboard's view, and the server.
struct Observed {
  SweepMetrics metrics;
  LiveJson live;
  std::chrono::steady_clock::time_point live_rendered;
  std::unique_ptr<StatusServer> server;
};

// The sweep directory (created for `run`, opened for `resume`), locked, with its plan and the
// checkpoints of what was done before.
struct OpenedSweep {
  SweepDir dir;
  std::uint64_t epoch = 0;
  std::string text;  // The sweep file's.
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
  if (options.resume_if_exists && SweepDir::Holds(options.dir)) {
    Result<SweepDir> dir = SweepDir::Open(options.dir);
    if (!dir) return dir.failure();
    Result<std::string> held = dir->SweepText();
    if (!held) return held.failure();
    if (Status same = SameSweep(*text, *options.sweep_file, *held, options.dir + "/sweep.txtpb");
        !same)
      return same.failure();
    spdlog::info("{} holds this sweep already: resuming it", options.dir);
    // The directory's text, byte for byte: it names the sweep on the wire.
    return std::make_pair(std::move(dir).value(), std::move(held).value());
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
  if (!options.version.empty()) {
    if (Status recorded = dir.RecordMaster(*epoch, options.version); !recorded) {
      return recorded.failure();
    }
  }
  if (options.extend_generations) {
    Result<std::string> extended = ExtendGenerations(dir, text, *options.extend_generations);
    if (!extended) return extended.failure();
    text = std::move(extended).value();
  }
  Result<std::uint32_t> model = dir.Model();
  if (!model) return model.failure();
  if (*model != pb::MODEL_VERSION_CURRENT) {
    spdlog::info("{} was begun under model {}: its treatments keep that model's defaults",
                 dir.path(), *model);
  }
  Result<SweepPlan> plan = ParseSweep(text, dir.path() + "/sweep.txtpb", *model);
  if (!plan) return plan.failure();
  Result<std::map<std::uint32_t, pb::RunCheckpoint>> checkpoints = dir.LoadCheckpoints();
  if (!checkpoints) return checkpoints.failure();
  return OpenedSweep{std::move(dir), *epoch, std::move(text), std::move(plan).value(),
                     std::move(checkpoints).value()};
}

// Decoding threads asked for; by default the cores the master's loop and its local workers
// leave free.
std::size_t DecodeThreads(const SweepRunOptions& options) {
  if (options.decode_threads >= 0) return static_cast<std::size_t>(options.decode_threads);
  const int cores = static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
  return static_cast<std::size_t>(std::max(0, cores - 1 - LocalWorkerCount(options)));
}

// What the progress line says of jobs to verify that wait for more workers; empty when none do.
std::string WaitNote(const VerificationWait& wait) {
  if (wait.jobs == 0) return {};
  return std::to_string(wait.jobs) + " jobs to verify wait for " +
         std::to_string(wait.more_workers) + " more workers";
}

// The metrics server asked for, started before the sweep loads (so /readyz can say it is
// loading), or nothing. Where it may listen is decided as for --bind.
Result<std::unique_ptr<Observed>> Observe(const SweepRunOptions& options,
                                          const Listening& listening) {
  if (options.metrics_bind.empty()) return std::unique_ptr<Observed>();
  if (!listening.curve && !options.insecure_bind &&
      !IsLoopbackEndpoint("tcp://" + options.metrics_bind)) {
    return Error{"--metrics-bind " + options.metrics_bind +
                 ": without CURVE keys (--curve-secret, --authorized-keys) only a loopback "
                 "address may serve metrics, such as 127.0.0.1:9464, unless --insecure-bind"};
  }
  auto observed = std::make_unique<Observed>();
  const auto stale = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(options.health_stale_s));
  std::vector<StatusPage> pages;
  if (options.dashboard) {
    const auto page = [] { return std::string(DashboardPage()); };
    pages.push_back({"/", "text/html; charset=utf-8", page});
    pages.push_back({"/dashboard", "text/html; charset=utf-8", page});
    pages.push_back(
        {"/dashboard.json", "application/json", [live = &observed->live] { return live->Get(); }});
  }
  Result<std::unique_ptr<StatusServer>> server =
      StatusServer::Start(options.metrics_bind, observed->metrics.registry(), stale, pages);
  if (!server) return server.failure();
  observed->server = std::move(server).value();
  spdlog::info("metrics on {}/metrics, health on /healthz and /readyz{}", observed->server->url(),
               options.dashboard ? ", dashboard on " + observed->server->url() + "/" : "");
  return observed;
}

// The dashboard's view rendered again when a generation was written, or a second after the last
// rendering (for the progress and the workers).
void ShowLive(Observed& observed, const SweepHistory& history, const SweepHistory::Live& now,
              bool new_generation) {
  const auto time = std::chrono::steady_clock::now();
  if (!new_generation && time - observed.live_rendered < std::chrono::seconds(1)) return;
  const pb::LiveView view = history.View(now);
  observed.live.Set(ToJsonLine(view), view.done());
  observed.live_rendered = time;
}

// Results in, jobs out, generations written, until the sweep is done, stopped, or fails.
Status Drive(SweepCore& core, WorkerService& service, const OpenedSweep& sweep,
             SweepDatabase* database, bool quiet, const std::atomic<bool>& stop, Observed* observed,
             SweepHistory& history) {
  Dispatcher& dispatcher = service.dispatcher();
  CoreSource source(core);
  ProgressLine progress(!quiet);
  LogLimiter notes_log{10, 10, std::chrono::seconds(60)};
  bool new_generation = true;  // Since the dashboard's view was last rendered.
  while (!core.Done() && !stop && !source.failed()) {
    dispatcher.Poll(std::chrono::milliseconds(100), source);
    if (core.fault()) return *core.fault();
    for (const std::string& note : core.TakeNotes()) {
      std::uint64_t left_out = 0;
      if (notes_log.Allow("", LogLimiter::Clock::now(), &left_out)) {
        spdlog::warn("{}{}", note, LeftOutNote(left_out));
      }
    }
    for (const CompletedGeneration& done : core.TakeCompleted()) {
      if (Status written = sweep.dir.WriteGeneration(sweep.plan, done.run, *done.checkpoint);
          !written) {
        return written;
      }
      if (database) {
        const GenerationCost cost{done.cache_lookups, done.cache_hits, done.compute_seconds};
        if (Status recorded = database->WriteGeneration(done.run, *done.checkpoint, cost);
            !recorded) {
          return recorded;
        }
      }
      LogGeneration(sweep.plan, done);
      history.See(done.run, *done.checkpoint);
      new_generation = true;
    }
    service.Reap();
    const SweepProgress now = core.Progress();
    progress.Update(now, dispatcher.workers(), WaitNote(dispatcher.verification_wait()), [&] {
      return history.View({sweep.epoch, now, dispatcher.workers(), dispatcher.jobs_in_flight()});
    });
    if (observed) {
      observed->metrics.Update({now, dispatcher.counters(), dispatcher.workers(),
                                dispatcher.jobs_in_flight(), history.BestByTreatment()});
      ShowLive(*observed, history,
               {sweep.epoch, now, dispatcher.workers(), dispatcher.jobs_in_flight()},
               new_generation);
      new_generation = false;
      observed->server->Turned();
    }
  }
  if (observed) {
    ShowLive(*observed, history,
             {sweep.epoch, core.Progress(), dispatcher.workers(), dispatcher.jobs_in_flight()},
             true);
  }
  progress.Finish(core.Progress(), dispatcher.workers(), [&] {
    return history.View(
        {sweep.epoch, core.Progress(), dispatcher.workers(), dispatcher.jobs_in_flight()});
  });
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
  Result<std::unique_ptr<Observed>> observed = Observe(options, *listening);
  if (!observed) return observed.failure();
  Result<OpenedSweep> sweep = OpenSweep(options);
  if (!sweep) return sweep.failure();
  SweepOptions sweep_options;
  sweep_options.max_active_runs = options.max_active_runs;
  sweep_options.cache = options.cache;
  sweep_options.verify_share = options.verify_share;
  sweep_options.cache_capacity = options.cache_entries;
  sweep_options.decode_threads = DecodeThreads(options);
  std::optional<SweepDatabase> database;
  if (options.database) {
    Result<SweepDatabase> opened =
        SweepDatabase::Open(sweep->dir.path() + "/results.sqlite", sweep->plan, sweep->text,
                            Provenance(sweep->dir, sweep->plan), sweep->checkpoints);
    if (!opened) return opened.failure();
    database = std::move(opened).value();
  }
  Result<SweepCore> core = SweepCore::Create(sweep->plan, sweep->checkpoints, sweep_options);
  if (!core) return Failure(core.error());
  const std::size_t resumed = sweep->checkpoints.size();
  SweepHistory history(sweep->plan, sweep->checkpoints);
  sweep->checkpoints.clear();  // The core holds what it needs.

  std::string previous_endpoint;
  if (!options.sweep_file) {
    if (Result<std::string> previous = sweep->dir.ReadEndpoint(); previous) {
      previous_endpoint = *previous;
    }
  }
  Result<std::string> bind = ChooseEndpoint(options, *listening, previous_endpoint);
  if (!bind) return bind.failure();
  Result<std::unique_ptr<WorkerService>> service =
      WorkerService::Listen(options, std::move(listening).value(), *bind, sweep->plan.sweep_id,
                            sweep->epoch, sweep->dir.path() + "/state");
  if (!service) return service.failure();
  if (Status written = sweep->dir.WriteEndpoint((*service)->endpoint()); !written) {
    return written.failure();
  }
  const SweepPlan& plan = sweep->plan;
  spdlog::info("sweep {} ({} runs of {} generations, {} treatments) epoch {}: listening on {}{}",
               plan.name.empty() ? plan.sweep_id : plan.name, plan.runs.size(), plan.generations,
               plan.treatments.size(), sweep->epoch, (*service)->endpoint(),
               resumed ? ", resuming " + std::to_string(resumed) + " runs" : std::string());
  if (Status started = (*service)->StartLocalWorkers(sweep->dir.path() + "/state/logs"); !started) {
    return started.failure();
  }

  if (*observed) (*observed)->server->SetReady(true);
  if (Status driven = Drive(*core, **service, *sweep, database ? &*database : nullptr,
                            options.quiet, stop, observed->get(), history);
      !driven) {
    return driven.failure();
  }
  if (!core->Done()) {
    spdlog::warn("stopped; `ribo-master resume {}` continues the sweep", sweep->dir.path());
    return SweepEnd::kStopped;
  }
  if (Status written = sweep->dir.WriteSummary(plan, core->final_best()); !written) {
    return written.failure();
  }
  if (database) {
    if (Status written = database->WriteSummary(core->final_best()); !written) {
      return written.failure();
    }
  }
  CoreSource source(*core);
  (*service)->SayGoodbye(source);
  spdlog::info("sweep done: {}/summary.csv", sweep->dir.path());
  if (Result<std::map<std::uint32_t, pb::RunCheckpoint>> done = sweep->dir.LoadCheckpoints();
      done) {
    for (const std::string& line : SummaryLines(plan, *done)) spdlog::info("{}", line);
  }
  if (options.dashboard) {
    const auto until = std::chrono::steady_clock::now() + kDashboardLastView;
    while (!(*observed)->live.LastServed() && std::chrono::steady_clock::now() < until) {
      (*observed)->server->Turned();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  return SweepEnd::kDone;
}

}  // namespace ribo
