// WorkerSession: the worker's side of the protocol as a pure state machine. The master's bytes,
// the evaluator's results and the time go in; what to send, evaluate, log, and whether to
// reconnect or exit come out. Serve() (serve.cc) owns the sockets, the evaluator thread and the
// clock, and does what the session says.
//
//   connect -> Hello sent -> Welcome: serving (jobs accepted, results forwarded, heartbeats)
//   Reset: hello again at once; Goodbye: queue dropped, then exit or wait for the next master;
//   silence for `missed_beats` heartbeats: the master is lost, reconnect with backoff;
//   Refusal or another protocol version: exit 3.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/util/log_limiter.h"
#include "common/util/log_line.h"
#include "ribo/v1/protocol.pb.h"
#include "ribo/v1/ribo.pb.h"

namespace ribo {

struct SessionConfig {
  std::uint32_t credit = 2;         // Jobs held at once: one running, the rest queued.
  double heartbeat_interval_s = 1;  // Until the master's Welcome says otherwise.
  std::uint32_t missed_beats = 3;   // Silence for this many beats: the master is lost.
  double min_backoff_s = 0.1;       // Between reconnection attempts, doubling up to the max.
  double max_backoff_s = 5;
  // The master ended its sweep: exit 0, or (false: --wait-for-next-sweep) wait for the next
  // master at the same endpoint, as a pool of workers on a machine does.
  bool exit_on_goodbye = true;
  bool curve = false;  // Only for the hints in log lines.
  std::string curve_public_key;
  std::string host;
  std::uint32_t pid = 0;
};

// What the shell is to do, in this order: log, clear the queue, send, evaluate, then reconnect
// or exit.
struct SessionActions {
  std::vector<LogLine> log;
  bool clear_queue = false;
  std::vector<std::string> send;                    // Encoded envelopes for the master.
  std::vector<::ribo::v1::EvaluationJob> evaluate;  // For the evaluator, in order.
  bool reconnect = false;                           // Close; connect again after NextBackoff().
  std::optional<int> exit;                          // Leave Serve with this status.
};

class WorkerSession {
 public:
  using Clock = std::chrono::steady_clock;

  explicit WorkerSession(SessionConfig config);

  // A new connection, opened at `now`: its Hello. Forgets the previous connection's Welcome.
  SessionActions Connect(Clock::time_point now);
  // One message from the master.
  SessionActions Receive(std::string_view bytes, Clock::time_point now);
  // An encoded result envelope from the evaluator: forwarded once welcomed, dropped before.
  SessionActions Forward(std::string bytes, Clock::time_point now);
  // The evaluator refused a job because its queue was full (a master never sends that many).
  SessionActions JobDropped(Clock::time_point now);
  // A CURVE handshake the master refused (`auth`: the key was not allowed; `value`: the ZAP
  // status or the error). Said once; libzmq retries by itself.
  SessionActions HandshakeFailed(bool auth, std::uint32_t value);
  // Time passing: a heartbeat when nothing was sent for one interval, and the master declared
  // lost after `missed_beats` intervals of silence.
  SessionActions Tick(Clock::time_point now);

  // The wait before the next connection; each call doubles the next, up to the maximum, and a
  // Welcome brings it back to the minimum.
  double NextBackoff();

  bool welcomed() const { return welcomed_; }
  double heartbeat_s() const { return heartbeat_s_; }

 private:
  void Send(::ribo::v1::Envelope envelope, Clock::time_point now, SessionActions& actions);
  // A warning about what the master sent, rate-limited.
  void Warn(std::string text, Clock::time_point now, SessionActions& actions);

  SessionConfig config_;
  double heartbeat_s_;
  double backoff_s_;
  bool welcomed_ = false;
  // A master ended its sweep and no other has welcomed this worker since: its silence is
  // expected, not a fault to warn of.
  bool after_goodbye_ = false;
  Clock::time_point last_heard_{};
  Clock::time_point last_sent_{};
  std::uint64_t malformed_ = 0;
  std::uint64_t failed_handshakes_ = 0;
  LogLimiter limiter_{10, 30, std::chrono::seconds(60)};
};

}  // namespace ribo
