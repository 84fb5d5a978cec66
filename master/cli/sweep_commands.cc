// Options, logging and signal handling for sweeps.
#include "master/cli/sweep_commands.h"

#include <spdlog/sinks/base_sink.h>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <mutex>

#include "common/cli/exit_status.h"
#include "common/cli/stop_signal.h"
#include "common/cli/version.h"
#include "master/sweep/progress_line.h"

namespace ribo {
namespace {

// Log lines on stderr first clear the live progress line, which the next update redraws.
class StderrSink : public spdlog::sinks::base_sink<std::mutex> {
 protected:
  void sink_it_(const spdlog::details::log_msg& msg) override {
    spdlog::memory_buf_t formatted;
    formatter_->format(msg, formatted);
    if (isatty(STDERR_FILENO)) ProgressLine::Erase();
    std::fwrite(formatted.data(), 1, formatted.size(), stderr);
  }
  void flush_() override { std::fflush(stderr); }
};

}  // namespace

SweepCommands::SweepCommands(CLI::App& app) {
  run_ = app.add_subcommand("run", "Run a sweep file into an output directory");
  run_->add_option("sweep", sweep_file_, "Sweep file (ribo.v1.Sweep in protobuf text format)")
      ->required()
      ->check(CLI::ExistingFile);
  AddShared(*run_);
  resume_ = app.add_subcommand("resume", "Continue a stopped sweep from its checkpoints");
  AddShared(*resume_);
  rescore_ = app.add_subcommand(
      "rescore",
      "Physics checks: every run's best robot evaluated again as evolved, with its motors held "
      "and under other solver seeds, through workers; writes DIR/rescore/NAME.csv");
  rescore_->add_option("dir", options_.dir, "The sweep's output directory (it may be running)")
      ->required();
  AddWorkerOptions(*rescore_);
  rescore_->add_option("--name", rescore_options_.name, "The output's name: DIR/rescore/NAME.csv")
      ->capture_default_str();
  rescore_
      ->add_option("--seeds", rescore_options_.rescore.seeds,
                   "Other solver seeds: ode_seed + 1 ... ode_seed + N")
      ->capture_default_str()
      ->check(CLI::Range(0U, kMaxRescoreSeeds));
  rescore_settings_ = std::make_unique<MessageOptions>(*rescore_, ::ribo::v1::SimulationSpec(),
                                                       "Model settings (replace the treatment's)");
  resume_
      ->add_option("--generations", options_.extend_generations,
                   "First raise the sweep's generations to N (in DIR/sweep.txtpb): finished runs "
                   "go on as if it had asked for N from the start")
      ->type_name("N")
      ->check(CLI::Range(1U, 1000000U));
}

void SweepCommands::AddShared(CLI::App& command) {
  if (&command == run_) {
    command.add_option("--out", options_.dir, "Output directory (created)")->required();
    command.add_flag("--resume-if-exists", options_.resume_if_exists,
                     "If --out already holds this sweep, resume it (another sweep there is an "
                     "error): one command for the first start and every restart");
  } else {
    command.add_option("dir", options_.dir, "The sweep's output directory")->required();
  }
  AddWorkerOptions(command);
  CLI::Option* metrics =
      command
          .add_option("--metrics-bind", options_.metrics_bind,
                      "Serve Prometheus metrics (/metrics), /healthz and /readyz over HTTP at "
                      "HOST:PORT (port 0: any); loopback only without keys, as --bind")
          ->type_name("HOST:PORT");
  command
      .add_flag("--dashboard", options_.dashboard,
                "Serve a live page of the sweep (fitness over generations, progress, workers) "
                "at / on the --metrics-bind server")
      ->needs(metrics);
  command
      .add_option("--health-stale-s", options_.health_stale_s,
                  "/healthz fails once the master's loop has not turned for this long")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 86400.0));
  command.add_option("--max-active-runs", options_.max_active_runs, "Runs in progress at once")
      ->capture_default_str()
      ->check(CLI::Range(1U, 100000U));
  command.add_flag("--no-cache", no_cache_, "Evaluate repeated fold patterns again");
  command.add_flag("--no-database", no_database_,
                   "Write no DIR/results.sqlite (the run CSVs and checkpoints are written either "
                   "way; `ribo-master export` makes the database from them later)");
  command
      .add_option("--cache-entries", options_.cache_entries,
                  "Fold patterns the cache keeps per treatment; beyond, the least recently used "
                  "goes (the output is the same, more robots are simulated)")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 32));
  command
      .add_option("--decode-threads", options_.decode_threads,
                  "Threads that decode genomes for the cache (default: the cores left beside the "
                  "master and its local workers; the output is the same for any number)")
      ->check(CLI::Range(0, 256));
  command
      .add_option(
          "--verify-share", options_.verify_share,
          "Share of jobs a second worker evaluates too, chosen by the runs' seeds; when the "
          "two disagree a third decides and the odd one is quarantined (needs 3 workers)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
}

void SweepCommands::AddWorkerOptions(CLI::App& command) {
  command
      .add_option("--bind", options_.bind,
                  "Listen on ENDPOINT for workers started elsewhere (ribo-worker --connect)")
      ->type_name("ENDPOINT");
  command.add_option("--local-workers", options_.local_workers,
                     "Worker processes to start here (default: one per core, none with --bind)");
  command.add_option("--worker-binary", options_.worker_binary, "The ribo-worker to start");
  command.add_flag("--quiet", options_.quiet, "No progress line");
  command.add_flag("--verbose", verbose_,
                   "On a terminal, also print the line of each run-generation (it always goes to "
                   "--log-file, and is printed when the output is not a terminal)");
  command.add_option("--log-file", log_file_, "Also log to this file");
  command.add_option("--log-level", log_level_, "trace, debug, info, warn, error")
      ->capture_default_str();
  command
      .add_option("--heartbeat-s", options_.heartbeat_interval_s,
                  "Heartbeat interval; a worker silent for 3 beats is lost")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  command
      .add_option("--job-deadline-s", options_.job_deadline_s,
                  "Send a job unanswered this long to another worker as well")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  command
      .add_option("--backup-after", options_.backup_after,
                  "An idle worker takes a backup copy of a job out this many median job times; "
                  "the first answer counts (0: no backups)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  command
      .add_option("--curve-secret", options_.curve_secret_file,
                  "The master's CURVE secret key (ribo-master keygen): encrypt, and admit only "
                  "workers listed in --authorized-keys")
      ->type_name("FILE");
  command
      .add_option("--authorized-keys", options_.authorized_keys,
                  "Public keys of the workers allowed to join: a file of keys, one a line, or a "
                  "directory of *.pub files")
      ->type_name("FILE_OR_DIR");
  command.add_flag("--insecure-bind", options_.insecure_bind,
                   "Allow --bind on a non-loopback address without keys (anyone who reaches it "
                   "can join)");
}

int SweepCommands::Rescore() {
  rescore_options_.workers = options_;
  if (Status applied = rescore_settings_->Apply(&rescore_options_.rescore.settings); !applied) {
    return ReportError("ribo-master", applied.failure());
  }
  if (rescore_options_.rescore.settings.ByteSizeLong() > 0 &&
      rescore_->get_option("--name")->count() == 0) {
    return ReportError("ribo-master",
                       Error{"rescore under model settings needs a --name of its own (the "
                             "default, model, is the sweep's own model)"});
  }
  const Result<std::optional<std::string>> written = RunRescore(rescore_options_, StopRequested());
  if (!written) {
    spdlog::error("{}", written.error());
    return ExitStatusOf(written.failure());
  }
  return written->has_value() ? kExitDone : StoppedExitStatus();
}

int SweepCommands::Run() {
  auto sink = std::make_shared<StderrSink>();
  std::vector<spdlog::sink_ptr> sinks{sink};
  if (!log_file_.empty()) {
    try {
      sinks.push_back(std::make_shared<spdlog::sinks::basic_file_sink_mt>(log_file_));
    } catch (const spdlog::spdlog_ex& e) {
      return ReportError("ribo-master", Error{"--log-file " + log_file_ + ": " + e.what()});
    }
  }
  const bool display = !options_.quiet && isatty(STDERR_FILENO);
  // Under the terminal's progress display a line a run-generation is too many: they go to the
  // log file only, unless --verbose.
  std::vector<spdlog::sink_ptr> generation_sinks = sinks;
  if (display && !verbose_) generation_sinks.erase(generation_sinks.begin());
  const auto make = [this](const std::string& name, const std::vector<spdlog::sink_ptr>& to) {
    auto logger = std::make_shared<spdlog::logger>(name, to.begin(), to.end());
    logger->set_pattern("%Y-%m-%d %H:%M:%S.%e [master] %l: %v");
    logger->set_level(spdlog::level::from_str(log_level_));
    logger->flush_on(spdlog::level::info);
    return logger;
  };
  spdlog::set_default_logger(make("ribo-master", sinks));
  spdlog::drop(kGenerationLogger);
  spdlog::register_logger(make(kGenerationLogger, generation_sinks));
  // With a progress display and a log file, info lines go to the log file only.
  if (display && !log_file_.empty()) sink->set_level(spdlog::level::warn);

  InstallStopHandlers();
  std::signal(SIGPIPE, SIG_IGN);
  if (rescore_->parsed()) return Rescore();
  options_.cache = !no_cache_;
  options_.database = !no_database_;
  if (run_->parsed()) options_.sweep_file = sweep_file_;
  options_.version = VersionLine("ribo-master");
  const Result<SweepEnd> end = RunSweep(options_, StopRequested());
  if (!end) {
    spdlog::error("{}", end.error());
    return ExitStatusOf(end.failure());
  }
  return *end == SweepEnd::kDone ? kExitDone : StoppedExitStatus();
}

}  // namespace ribo
