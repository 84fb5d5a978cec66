// DispatcherCore: the master's side of the protocol as a pure state machine. A worker's message
// (its routing id, its bytes, the time) or the time alone goes in; what to send to whom and what
// to log comes out, and results go to the job source. Dispatcher (dispatcher.h) owns the socket
// and the clock and does what the core says.
//
//   Hello -> Welcome; jobs to its credit (at most kMaxCredit), longest-waiting credit first;
//   a result counts only from the worker that holds that attempt of that job, and goes to the
//   source, which may find it impossible: dropped, the worker told (Fault), the job sent again;
//   silent for `missed_beats` heartbeats: the worker is lost and its jobs go to others;
//   a job past its deadline goes to another worker too, and each holder loses a credit;
//   an idle worker takes a backup copy of a job out for `backup_after` median job times;
//   a job to verify goes to workers until two agree (verification.h); a worker two others
//   contradicted is quarantined: refused for the rest of the sweep;
//   stale, duplicated, unsolicited and malformed messages are dropped and counted, and the lines
//   peers can cause are rate-limited.
//
// The job source is called, not sent actions: whether a result could be true decides at once
// what the core does next (count it, or send the job again).
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "common/net/envelope.h"
#include "common/util/log_limiter.h"
#include "common/util/log_line.h"
#include "master/cluster/verification.h"
#include "ribo/v1/protocol.pb.h"

namespace ribo {

// Where jobs come from and results go: the sweep, or a test's stand-in.
class JobSource {
 public:
  virtual ~JobSource() = default;
  virtual std::optional<OutgoingJob> NextJob() = 0;
  // Whether a result could be true, without taking it: asked of each answer to a verified job
  // before a second worker confirms it. By default every result could.
  virtual ResultVerdict Check(const ::ribo::v1::EvaluationResult& /*result*/) { return {}; }
  // The first result of a job handed out by NextJob from the worker that holds it; for a job
  // to verify, the answer two workers gave.
  virtual ResultVerdict Accept(const ::ribo::v1::EvaluationResult& result,
                               const ResultOrigin& origin) = 0;
  // `worker` gave an answer two other workers contradicted. The source takes back what it can
  // of that worker's unverified results and hands those jobs out again.
  virtual void Quarantined(const std::string& /*worker*/) {}
};

// The sweep the master serves, and its heartbeat, deadline and backup policy.
struct DispatcherCoreConfig {
  std::string sweep_id;
  std::uint64_t epoch = 0;
  double heartbeat_interval_s = 1.0;
  std::uint32_t missed_beats = 3;  // Silent this many beats: the worker is lost.
  double job_deadline_s = 120.0;   // A job unanswered this long is sent to another worker too.
  // A worker with free credit and nothing to send takes a backup copy of the oldest job that
  // has been out this many median job times (of the last DispatcherCore::kJobTimesKept
  // answers); the first answer counts. 0: no backups.
  double backup_after = 2.0;
};

struct DispatcherCounters {
  std::uint64_t jobs_sent = 0;
  std::uint64_t results = 0;           // First results, passed on.
  std::uint64_t resent = 0;            // Jobs sent again (lost worker or deadline).
  std::uint64_t stale = 0;             // Results of another sweep or master epoch.
  std::uint64_t duplicates = 0;        // Results of jobs already answered, or never sent.
  std::uint64_t unsolicited = 0;       // Results from a peer that does not hold that attempt.
  std::uint64_t faulty = 0;            // Impossible results (see ResultVerdict).
  std::uint64_t deadlines_missed = 0;  // Per worker and job.
  std::uint64_t log_lines_suppressed = 0;
  std::uint64_t malformed = 0;  // Bytes that were not a protocol message.
  std::uint64_t refused = 0;    // Workers of another protocol version, or quarantined.
  std::uint64_t workers_lost = 0;
  std::uint64_t keys_refused = 0;   // Connections refused for an unlisted key (the socket's).
  std::uint64_t verified = 0;       // Jobs whose answer two workers gave.
  std::uint64_t disagreements = 0;  // Answers to a verified job unlike every other so far.
  std::uint64_t quarantined = 0;    // Workers refused for the rest of the sweep.
  std::uint64_t backups = 0;        // Backup copies sent of jobs out too long.
  std::uint64_t backups_won = 0;    // Backups answered while the first holder still had the job.
};

// An encoded envelope for one worker.
struct PeerMessage {
  std::string peer;   // Its routing id.
  std::string bytes;  // The envelope.
  // Set for jobs and heartbeats: when the message cannot be sent, the shell reports it
  // (DispatcherCore::Unreachable) and the worker is lost for this reason. Unset: sent as well
  // as it can be.
  const char* lost_if_unsent = nullptr;

  bool operator==(const PeerMessage&) const = default;
};

// What the shell is to do: write the log lines, then send the messages in order.
struct DispatcherActions {
  std::vector<LogLine> log;
  std::vector<PeerMessage> send;
};

class DispatcherCore {
 public:
  using Clock = std::chrono::steady_clock;

  // Answers whose job times make the median that backups are measured against.
  static constexpr std::size_t kJobTimesKept = 64;
  static constexpr std::size_t kJobTimesNeeded = 8;  // Fewer: no backups yet.

  explicit DispatcherCore(DispatcherCoreConfig config);
  DispatcherCore(const DispatcherCore&) = delete;
  DispatcherCore& operator=(const DispatcherCore&) = delete;

  // One message of two frames from the worker with routing id `peer`: `bytes`, checked here.
  // `key_name` names the CURVE key the peer connected with, for the log; empty without keys.
  DispatcherActions Receive(std::string_view peer, std::string_view bytes,
                            std::string_view key_name, Clock::time_point now, JobSource& source);
  // A message of `frames` frames (the routing id included) where two belong: dropped, counted.
  DispatcherActions Misframed(std::string_view peer, std::size_t frames, Clock::time_point now);
  // Time passing, after each batch of messages: heartbeats to workers sent nothing for an
  // interval, silent workers lost, late jobs sent again (checked at most every 20 ms); then
  // jobs for every free credit, and whether jobs to verify wait for more workers.
  DispatcherActions Tick(Clock::time_point now, JobSource& source);
  // A message marked `lost_if_unsent` could not be sent to `peer`: the worker is lost for
  // `why`, and its jobs go to others at once.
  DispatcherActions Unreachable(std::string_view peer, const char* why, Clock::time_point now,
                                JobSource& source);
  // A Goodbye to every worker: the sweep is over.
  DispatcherActions Goodbye(Clock::time_point now);

  std::size_t workers() const { return workers_.size(); }
  std::size_t jobs_in_flight() const { return in_flight_.size(); }
  const DispatcherCounters& counters() const { return counters_; }
  // As of the last Tick.
  const VerificationWait& verification_wait() const { return wait_; }

 private:
  using Key = SweepJobKey;

  struct Holding {
    std::uint32_t attempt = 0;
    Clock::time_point sent;
  };
  struct Worker {
    std::string name;          // host:pid, for logs (printable, bounded).
    std::uint32_t credit = 1;  // As asked in its hello, at most kMaxCredit.
    // Deadlines missed since its last good result; each costs a credit until it answers.
    std::uint32_t misses = 0;
    std::map<Key, Holding> outstanding;  // Jobs sent to it and not answered.
    Clock::time_point last_heard;
    Clock::time_point last_sent;
    std::uint32_t usable_credit() const { return credit > misses ? credit - misses : 0; }
  };
  struct InFlight {
    std::string job;                               // Serialised, as OutgoingJob::job.
    std::uint32_t attempt = 0;                     // Of the latest send.
    std::map<std::string, std::uint32_t> holders;  // Workers that have it: the attempt each has.
    std::set<std::string> avoid;  // Workers that missed its deadline or answered it impossibly.
    Clock::time_point deadline;
    Clock::time_point sent;  // Of the latest send.
    std::string backed_up;   // The holder a backup copy was sent for, if one was.
    bool verify = false;
    Votes votes;  // A job to verify: its answers so far.
  };
  enum class SendKind : std::uint8_t { kFirst, kResend, kBackup };

  void HandleResult(const std::string& peer, const ::ribo::v1::EvaluationResult& result,
                    Clock::time_point now, JobSource& source, DispatcherActions& actions);
  // An answer to a job to verify: kept until two workers agree, then passed on.
  void HandleAnswer(const std::string& peer, const Key& key, InFlight& flight,
                    const ::ribo::v1::EvaluationResult& result, Clock::time_point now,
                    JobSource& source, DispatcherActions& actions);
  // A result the source found impossible: dropped, the worker told, the job sent elsewhere.
  void RefuseFaulty(const std::string& peer, const Key& key, InFlight& flight,
                    const ::ribo::v1::EvaluationResult& result, const std::string& reason,
                    Clock::time_point now, DispatcherActions& actions);
  // The first result of a job that counts: a credit back for a worker that missed deadlines.
  void Answered(const std::string& peer, const Key& key);
  // Refuses `peer` for the rest of the sweep: its answer to `key` was contradicted.
  void Quarantine(const std::string& peer, const Key& key, Clock::time_point now, JobSource& source,
                  DispatcherActions& actions);
  void Dispatch(Clock::time_point now, JobSource& source, DispatcherActions& actions);
  // A job to send again that `peer` may take: not one it holds, nor one it failed while
  // another worker could take it.
  std::optional<Key> TakeRetry(const std::string& peer);
  // The oldest unverified job with one holder, not `peer`, out for backup_after median job
  // times, if there is one.
  std::optional<Key> TakeBackup(const std::string& peer, Clock::time_point now);
  void SendJob(const std::string& peer, const Key& key, InFlight& flight, SendKind kind,
               Clock::time_point now, DispatcherActions& actions);
  // A counted answer from `peer`, `job_time` after it was sent: the time kept, and when it beat
  // the holder a backup was sent for, that holder loses a credit (it keeps one).
  void Timed(const std::string& peer, InFlight& flight, Clock::duration job_time);
  void Expire(Clock::time_point now, DispatcherActions& actions);
  void Lose(const std::string& peer, const char* why, Clock::time_point now,
            DispatcherActions& actions);
  // Finds the jobs to verify that wait for more workers, and says so when that begins or ends.
  void CheckVerificationWait(DispatcherActions& actions);
  // `envelope` for `peer`, stamped with the protocol version.
  void Send(const std::string& peer, ::ribo::v1::Envelope& envelope, Clock::time_point now,
            DispatcherActions& actions, const char* lost_if_unsent = nullptr);
  void Refuse(const std::string& peer, const std::string& reason, Clock::time_point now,
              DispatcherActions& actions);
  // A line about `peer` unless its rate is exceeded (then counted), with the count of lines
  // left out before it. `text` is made only when the line is written.
  template <class Text>
  void LogAbout(std::string_view peer, LogLevel level, Clock::time_point now,
                DispatcherActions& actions, const Text& text);

  DispatcherCoreConfig config_;
  std::map<std::string, Worker> workers_;  // By routing id.
  std::set<std::string> quarantined_;      // Routing ids refused for the rest of the sweep.
  std::deque<std::string> ready_;          // One entry per free credit, longest waiting first.
  std::map<Key, InFlight> in_flight_;
  std::deque<Key> retry_;  // Jobs to send again before new ones.
  DispatcherCounters counters_;
  std::deque<double> job_times_s_;  // Of the last kJobTimesKept counted answers.
  VerificationWait wait_;
  Clock::time_point last_expire_{};
  ReusableArena arena_;  // Holds each received envelope; reset after handling it.
  LogLimiter log_limiter_{5, 50, std::chrono::seconds(60)};
  std::uint64_t log_suppressed_ = 0;  // Lines left out since the last written, for its text.
};

}  // namespace ribo
