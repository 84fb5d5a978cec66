// Dispatcher: the master's socket. Binds a ROUTER, welcomes workers, hands each job to the
// worker that has waited longest with free credit, re-queues the jobs of workers that fall
// silent, re-sends jobs past their deadline, and passes each job's first result to the job
// source. Every peer is treated as hostile: a result counts only from the worker that holds
// that attempt of that job; an impossible one is dropped and its job sent to another worker; a
// worker that misses deadlines loses credit; stale, duplicated, unsolicited and malformed
// messages are dropped and counted, and the lines they cause are rate-limited. A job the source
// marks `verify` goes to a second worker as well, and to a third if the two disagree; a worker
// whose answer two others contradicted is quarantined: refused for the rest of the sweep.
#pragma once

#include <google/protobuf/arena.h>

#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>
#include <zmq.hpp>

#include "common/net/curve_keys.h"
#include "common/net/envelope.h"
#include "common/util/log_limiter.h"
#include "common/util/result.h"
#include "master/cluster/zap_handler.h"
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

struct DispatcherConfig {
  std::string sweep_id;
  std::uint64_t epoch = 0;
  double heartbeat_interval_s = 1.0;
  std::uint32_t missed_beats = 3;  // Silent this many beats: the worker is lost.
  double job_deadline_s = 120.0;   // A job unanswered this long is sent to another worker too.
  // A worker with free credit and nothing to send takes a backup copy of the oldest job that
  // has been out this many median job times (of the last kJobTimesKept answers); the first
  // answer counts. 0: no backups.
  double backup_after = 2.0;
  // Set: CURVE encryption, and only workers whose public keys are listed may connect.
  struct Curve {
    CurveKeyPair server;  // The master's key pair.
    AllowList authorized;
  };
  std::optional<Curve> curve;
  // The time for the credit, deadline and heartbeat policy; a test may drive it by hand.
  std::function<std::chrono::steady_clock::time_point()> clock = std::chrono::steady_clock::now;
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
  std::uint64_t refused = 0;    // Workers of another protocol version.
  std::uint64_t workers_lost = 0;
  std::uint64_t keys_refused = 0;   // Connections refused for an unlisted key (CURVE only).
  std::uint64_t verified = 0;       // Jobs whose answer two workers gave.
  std::uint64_t disagreements = 0;  // Answers to a verified job unlike every other so far.
  std::uint64_t quarantined = 0;    // Workers refused for the rest of the sweep.
  std::uint64_t backups = 0;        // Backup copies sent of jobs out too long.
  std::uint64_t backups_won = 0;    // Backups answered while the first holder still had the job.
};

// Jobs to verify that no connected worker may answer: every one of them has answered already.
// They go on the moment enough other workers join.
struct VerificationWait {
  std::size_t jobs = 0;          // Jobs waiting so.
  std::size_t more_workers = 0;  // Workers more that the neediest of them waits for.

  bool operator==(const VerificationWait&) const = default;
};

class Dispatcher {
 public:
  // Answers whose job times make the median that backups are measured against.
  static constexpr std::size_t kJobTimesKept = 64;
  static constexpr std::size_t kJobTimesNeeded = 8;  // Fewer: no backups yet.

  // Binds `endpoint` (e.g. tcp://127.0.0.1:* picks a free port). Throws zmq::error_t when the
  // endpoint cannot be bound: a start-up failure for main to report.
  Dispatcher(zmq::context_t& context, const std::string& endpoint, DispatcherConfig config);

  // The bound endpoint, with the port resolved.
  const std::string& endpoint() const { return endpoint_; }

  // Waits up to `timeout` for messages, handles them, sends jobs to free credit, heartbeats,
  // and expires silent workers and late jobs.
  void Poll(std::chrono::milliseconds timeout, JobSource& source);

  // Tells every worker the sweep is over.
  void SayGoodbye();

  std::size_t workers() const { return workers_.size(); }
  std::size_t jobs_in_flight() const { return in_flight_.size(); }
  const DispatcherCounters& counters() const { return counters_; }
  // As of the last poll.
  const VerificationWait& verification_wait() const { return wait_; }

 private:
  using Clock = std::chrono::steady_clock;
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
    // A verified job's answers so far, one per worker: who gave it, and its outcome as bytes
    // (the result without attempt and compute time).
    struct Answer {
      std::string worker;
      std::string outcome;
      ::ribo::v1::EvaluationResult result;
    };
    std::vector<Answer> answers;
    bool AnsweredBy(const std::string& peer) const;
  };

  void Receive(JobSource& source);
  void Handle(const std::string& peer, std::string_view bytes, std::string_view key_name,
              JobSource& source);
  void HandleResult(const std::string& peer, const ::ribo::v1::EvaluationResult& result,
                    JobSource& source);
  // An answer to a job to verify: kept until two workers agree, then passed on.
  void HandleAnswer(const std::string& peer, const Key& key, InFlight& flight,
                    const ::ribo::v1::EvaluationResult& result, JobSource& source);
  // A result the source found impossible: dropped, the worker told, the job sent elsewhere.
  void RefuseFaulty(const std::string& peer, const Key& key, InFlight& flight,
                    const ::ribo::v1::EvaluationResult& result, const std::string& reason);
  // The first result of a job that counts: a credit back for a worker that missed deadlines.
  void Answered(const std::string& peer, const Key& key);
  // Refuses `peer` for the rest of the sweep: its answer to `key` was contradicted.
  void Quarantine(const std::string& peer, const Key& key, JobSource& source);
  void Dispatch(JobSource& source);
  // A job to send again that `peer` may take: not one it holds, nor one it failed while
  // another worker could take it.
  std::optional<Key> TakeRetry(const std::string& peer);
  // Whether the line about `peer` may be logged now; counts those that may not.
  bool MayLog(const std::string& peer);
  void Expire();
  void Lose(const std::string& peer, const char* why);
  // Finds the jobs to verify that wait for more workers, and says so when that begins or ends.
  void CheckVerificationWait();
  bool Send(const std::string& peer, ::ribo::v1::Envelope& envelope);
  bool SendBytes(const std::string& peer, const std::string& bytes);
  enum class SendKind : std::uint8_t { kFirst, kResend, kBackup };
  void SendJob(const std::string& peer, const Key& key, InFlight& flight, SendKind kind);
  // The oldest unverified job with one holder, not `peer`, out for backup_after median job
  // times, if there is one.
  std::optional<Key> TakeBackup(const std::string& peer);
  // A counted answer to `key` from `peer`, `job_time` after it was sent: the time kept, and
  // when it beat the holder a backup was sent for, that holder loses a credit (it keeps one).
  void Timed(const std::string& peer, InFlight& flight, Clock::duration job_time);

  DispatcherConfig config_;
  std::optional<ZapHandler> zap_;  // Before the socket, which it authenticates.
  zmq::socket_t socket_;
  std::string endpoint_;
  std::map<std::string, Worker> workers_;  // By routing id.
  std::set<std::string> quarantined_;      // Routing ids refused for the rest of the sweep.
  std::deque<std::string> ready_;          // One entry per free credit, longest waiting first.
  std::map<Key, InFlight> in_flight_;
  std::deque<Key> retry_;  // Jobs to send again before new ones.
  DispatcherCounters counters_;
  std::deque<double> job_times_s_;  // Of the last kJobTimesKept counted answers.
  VerificationWait wait_;
  Clock::time_point last_expire_;
  ReusableArena arena_;  // Holds each received envelope; reset after handling it.
  LogLimiter log_limiter_{5, 50, std::chrono::seconds(60)};
  std::uint64_t log_suppressed_ = 0;  // Lines left out since the last written, for its text.
};

}  // namespace ribo
