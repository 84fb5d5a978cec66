// RunSweep: the master's main loop. Opens or creates the sweep directory, takes its lock,
// binds the dispatcher, starts local workers if asked, and turns results into generations,
// checkpoints and files until every run is done or it is told to stop.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "common/util/result.h"

namespace ribo {

// The spdlog logger the line of each run-generation goes to, when one is registered under this
// name (the command line routes it: to the log file alone under a terminal's progress display);
// the default logger otherwise.
inline constexpr char kGenerationLogger[] = "ribo-master.generations";

struct SweepRunOptions {
  std::string dir;
  std::optional<std::string> sweep_file;  // Set for `run`; unset for `resume`.
  // `run` on a directory that already holds the same sweep resumes it (another sweep there is
  // refused); without it, `run` refuses any directory that holds a sweep.
  bool resume_if_exists = false;
  // `resume` only: first raise the sweep's generations to this (never lower them); finished runs
  // go on from their last generation as if the sweep had asked for this many from the start.
  std::optional<std::uint32_t> extend_generations;
  std::string bind;           // Empty: tcp://127.0.0.1:*; on resume, the endpoint used before.
  int local_workers = -1;     // -1: one per core without --bind, none with it.
  std::string worker_binary;  // Empty: DefaultWorkerBinary().
  bool quiet = false;
  // Serve metrics, /healthz and /readyz over HTTP here (HOST:PORT); empty: none. Loopback only
  // unless the sweep has CURVE keys or insecure_bind, as for `bind`.
  std::string metrics_bind;
  double health_stale_s = 60.0;  // /healthz fails once the loop has not turned for this long.
  // Also serve the live dashboard (/ and /dashboard, fed by /dashboard.json) there.
  bool dashboard = false;
  double heartbeat_interval_s = 1.0;
  double job_deadline_s = 120.0;
  double backup_after = 2.0;  // Median job times before an idle worker backs up a job; 0: never.
  std::uint32_t max_active_runs = 64;
  bool cache = true;
  bool database = true;                // DIR/results.sqlite (sweep_database.h).
  double verify_share = 0.0;           // Of jobs a second worker evaluates too (SweepOptions).
  std::size_t cache_entries = 100000;  // Per treatment (SweepOptions::cache_capacity).
  int decode_threads = -1;  // -1: the cores beside the master's loop and its local workers.
  // CURVE: the master's secret key file and the workers' public keys (a file or a directory of
  // *.pub files). Both set: encrypted, and only listed workers may join; both empty: no keys.
  std::string curve_secret_file;
  std::string authorized_keys;
  bool insecure_bind = false;  // Allow a non-loopback --bind without keys (with a warning).
  // The program's version line, recorded in DIR/state/masters; empty: none recorded.
  std::string version;
};

// How a sweep that did not fail ended.
enum class SweepEnd : std::uint8_t {
  kDone,
  kStopped,  // By `stop`; `resume` continues it.
};

// An error is bad input (the sweep file, the directory, an option: ErrorKind::kInvalidInput) or
// a failure to go on (a write, a worker binary that will not start: ErrorKind::kFailed).
Result<SweepEnd> RunSweep(const SweepRunOptions& options, const std::atomic<bool>& stop);

}  // namespace ribo
