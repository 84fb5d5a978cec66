// Serve: the worker's socket loop. Connects to a master, says Hello, evaluates the jobs it is
// sent (one at a time, up to `credit` queued), returns results, beats its heart, and when the
// master goes silent or restarts, reconnects with exponential backoff and serves the new one.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "common/cli/exit_status.h"
#include "common/net/curve_keys.h"
#include "worker/serve/evaluator_thread.h"
#include "worker/serve/session.h"

namespace ribo {

// What a serving worker has done so far, for its metrics (ribo-worker --metrics-bind).
struct ServeProgress {
  std::uint64_t jobs_received = 0;  // Jobs the master sent, queued for the evaluator.
  std::uint64_t results_sent = 0;   // Results forwarded to a master.
  std::uint64_t connections = 0;    // Connections opened (a master lost or restarted: another).
  bool welcomed = false;            // A master has welcomed this connection.
};

struct ServeOptions {
  std::string endpoint;  // The master's, e.g. tcp://10.0.0.5:5555.
  // The protocol's numbers: credit, heartbeats, backoff, whether a Goodbye ends the worker.
  // Serve fills in the rest (host, pid, key) itself.
  SessionConfig session;
  // Set: CURVE, with this worker's key pair, talking only to the master holding `master_key`.
  struct Curve {
    CurveKeyPair own;
    std::string master_key;  // Z85 public key.
  };
  std::optional<Curve> curve;
  StragglerTest straggler;  // Test-only: late or withheld results.
  // Called each time the loop turns (at least every 100 ms while connected).
  std::function<void(const ServeProgress&)> on_turn;
};

// Exit codes of Serve: kServeStopped when a stop was requested or a Goodbye came with
// exit_on_goodbye; kExitRefused (common/cli/exit_status.h) when the master refused this worker.
inline constexpr int kServeStopped = kExitDone;

// Runs until `stop` becomes true (checked at least every 100 ms), a refusal, or a Goodbye when
// exit_on_goodbye. Logs through spdlog's default logger.
int Serve(const ServeOptions& options, const std::atomic<bool>& stop);

}  // namespace ribo
