// Wiring of a rescore: the sweep read, the jobs planned, the workers served, the CSV written.
#include "master/sweep/run_rescore.h"

#include <google/protobuf/text_format.h>
#include <spdlog/spdlog.h>

#include <filesystem>

#include "common/cli/progress_bar.h"
#include "common/net/envelope.h"
#include "common/proto/message_io.h"
#include "common/util/log_limiter.h"
#include "master/sweep/sweep_dir.h"
#include "master/sweep/worker_service.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;

// The jobs, handed out in order; each answer is kept for its job alone.
class RescoreSource : public JobSource {
 public:
  explicit RescoreSource(const std::vector<RescoreJob>& jobs)
      : jobs_(jobs), results_(jobs.size()), answered_(jobs.size(), false) {}

  std::optional<OutgoingJob> NextJob() override {
    if (next_ >= jobs_.size()) return std::nullopt;
    return ToOutgoing(jobs_[next_++].job);
  }
  ResultVerdict Check(const pb::EvaluationResult& result) override {
    const std::uint32_t index = result.key().run();
    if (index >= jobs_.size()) return {true, "a job that was never sent"};
    std::string fault = RescoreFault(jobs_[index], result);
    return {!fault.empty(), std::move(fault)};
  }
  ResultVerdict Accept(const pb::EvaluationResult& result,
                       const ResultOrigin& /*origin*/) override {
    ResultVerdict verdict = Check(result);
    if (verdict.faulty) return verdict;
    const std::uint32_t index = result.key().run();
    if (answered_[index]) return {};
    answered_[index] = true;
    results_[index] = result;
    ++done_;
    std::uint64_t left_out = 0;
    if (result.status() == pb::INVALID_INPUT &&
        invalid_log_.Allow("", LogLimiter::Clock::now(), &left_out)) {
      spdlog::warn("a worker could not evaluate check {}: {}{}", index,
                   Printable(result.reason(), 200), LeftOutNote(left_out));
    }
    return {};
  }

  bool Done() const { return done_ == jobs_.size(); }
  std::size_t done() const { return done_; }
  const std::vector<pb::EvaluationResult>& results() const { return results_; }

 private:
  const std::vector<RescoreJob>& jobs_;
  std::vector<pb::EvaluationResult> results_;
  std::vector<bool> answered_;
  std::size_t next_ = 0;
  std::size_t done_ = 0;
  LogLimiter invalid_log_{10, 10, std::chrono::seconds(60)};
};

}  // namespace

Result<std::optional<std::string>> RunRescore(const RescoreRunOptions& options,
                                              const std::atomic<bool>& stop) {
  if (!IsPlainName(options.name)) {
    return Error{"--name \"" + options.name +
                 "\": letters, digits, '-', '_' or '.', not only dots"};
  }
  Result<Listening> listening = CheckListening(options.workers);
  if (!listening) return listening.failure();
  Result<SweepOnDisk> sweep = ReadSweepDir(options.workers.dir);
  if (!sweep) return sweep.failure();
  Result<std::vector<RescoreJob>> jobs =
      PlanRescore(sweep->plan, sweep->checkpoints, options.rescore);
  if (!jobs) return jobs.failure();
  if (jobs->empty()) return Error{options.workers.dir + ": no run has a best robot yet"};

  const std::string out_dir = options.workers.dir + "/rescore";
  const std::string state_dir = out_dir + "/state-" + options.name;
  std::error_code error;
  std::filesystem::create_directories(state_dir + "/logs", error);
  if (error) return Failure(state_dir + ": cannot create: " + error.message());

  Result<std::string> bind = ChooseEndpoint(options.workers, *listening, "");
  if (!bind) return bind.failure();
  // Its own sweep id: no answer to a job of the sweep itself, or of another rescore, is taken.
  const std::string sweep_id = "rescore-" + sweep->plan.sweep_id + "-" + options.name;
  Result<std::unique_ptr<WorkerService>> service = WorkerService::Listen(
      options.workers, std::move(listening).value(), *bind, sweep_id, 1, state_dir);
  if (!service) return service.failure();
  const std::size_t checks = 2 + options.rescore.seeds;
  spdlog::info("rescore {} of {}: {} runs x {} checks; listening on {}", options.name,
               options.workers.dir, jobs->size() / checks, checks, (*service)->endpoint());
  if (Status started = (*service)->StartLocalWorkers(state_dir + "/logs"); !started) {
    return started.failure();
  }

  RescoreSource source(*jobs);
  {
    ProgressBar bar("rescore " + options.name, stderr);
    while (!source.Done() && !stop) {
      (*service)->dispatcher().Poll(std::chrono::milliseconds(100), source);
      (*service)->Reap();
      if (!options.workers.quiet) bar.Update(source.done(), jobs->size());
    }
  }
  if (!source.Done()) {
    spdlog::warn("stopped after {} of {} checks; nothing written", source.done(), jobs->size());
    return std::optional<std::string>();
  }
  const std::string csv_path = out_dir + "/" + options.name + ".csv";
  if (Status written =
          WriteFileAtomically(csv_path, RescoreCsv(sweep->plan, *jobs, source.results()));
      !written) {
    return written.failure();
  }
  std::string settings;
  google::protobuf::TextFormat::PrintToString(options.rescore.settings, &settings);
  if (Status written = WriteFileAtomically(
          out_dir + "/" + options.name + ".txtpb",
          "# The settings `ribo-master rescore` merged into every treatment's simulation, and its "
          "solver seeds: " +
              std::to_string(options.rescore.seeds) + "\n" + settings);
      !written) {
    return written.failure();
  }
  (*service)->SayGoodbye(source);
  spdlog::info("rescore done: {}", csv_path);
  return std::optional<std::string>(csv_path);
}

}  // namespace ribo
