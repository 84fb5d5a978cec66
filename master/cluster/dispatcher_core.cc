// The master's protocol state machine.
#include "master/cluster/dispatcher_core.h"

#include <algorithm>
#include <utility>

#include "common/util/seconds.h"

namespace ribo {

namespace pb = ::ribo::v1;

DispatcherCore::DispatcherCore(DispatcherCoreConfig config) : config_(std::move(config)) {}

template <class Text>
void DispatcherCore::LogAbout(std::string_view peer, LogLevel level, Clock::time_point now,
                              DispatcherActions& actions, const Text& text) {
  if (!log_limiter_.Allow(peer, now, &log_suppressed_)) {
    ++counters_.log_lines_suppressed;
    return;
  }
  actions.log.push_back({level, text() + LeftOutNote(log_suppressed_)});
}

void DispatcherCore::Send(const std::string& peer, pb::Envelope& envelope, Clock::time_point now,
                          DispatcherActions& actions, const char* lost_if_unsent) {
  actions.send.push_back({peer, EncodeEnvelope(envelope), lost_if_unsent});
  if (auto it = workers_.find(peer); it != workers_.end()) it->second.last_sent = now;
}

void DispatcherCore::Refuse(const std::string& peer, const std::string& reason,
                            Clock::time_point now, DispatcherActions& actions) {
  pb::Envelope refusal;
  refusal.mutable_refusal()->set_reason(reason);
  Send(peer, refusal, now, actions);
}

DispatcherActions DispatcherCore::Misframed(std::string_view peer, std::size_t frames,
                                            Clock::time_point now) {
  DispatcherActions actions;
  ++counters_.malformed;
  LogAbout(peer, LogLevel::kWarn, now, actions, [&] {
    return "dropped a message of " + std::to_string(frames) + " frames (expected 2)";
  });
  return actions;
}

DispatcherActions DispatcherCore::Receive(std::string_view peer_id, std::string_view bytes,
                                          std::string_view key_name, Clock::time_point now,
                                          JobSource& source) {
  DispatcherActions actions;
  const std::string peer(peer_id);
  struct ResetArena {
    ReusableArena& arena;
    ~ResetArena() { arena.Reset(); }
  } arena_guard{arena_};
  pb::Envelope& envelope = *google::protobuf::Arena::CreateMessage<pb::Envelope>(arena_.get());
  if (Status decoded = DecodeEnvelopeInto(bytes, &envelope); !decoded) {
    ++counters_.malformed;
    LogAbout(peer, LogLevel::kWarn, now, actions, [&] {
      return "dropped a message: " + decoded.error() + " (" + std::to_string(counters_.malformed) +
             " so far)";
    });
    return actions;
  }
  if (envelope.protocol_version() != kProtocolVersion) {
    ++counters_.refused;
    const std::string reason = "protocol version " + std::to_string(envelope.protocol_version()) +
                               " is not this master's " + std::to_string(kProtocolVersion);
    LogAbout(peer, LogLevel::kWarn, now, actions, [&] {
      return "refused a worker" +
             (envelope.has_hello() ? " on " + Printable(envelope.hello().host()) + " pid " +
                                         std::to_string(envelope.hello().pid())
                                   : std::string()) +
             ": " + reason;
    });
    Refuse(peer, reason, now, actions);
    return actions;
  }

  if (quarantined_.contains(peer)) {
    ++counters_.refused;
    Refuse(peer, kQuarantinedReason, now, actions);
    return actions;
  }
  if (envelope.has_hello() && envelope.hello().model_version() != kModelVersion) {
    // It would evaluate the jobs under another model, and its results would pass for this one's.
    ++counters_.refused;
    const std::uint32_t theirs = envelope.hello().model_version();
    const std::string reason =
        "model version " +
        (theirs == 0 ? std::string("0 (a build before model versions)") : std::to_string(theirs)) +
        " is not this master's " + std::to_string(kModelVersion);
    LogAbout(peer, LogLevel::kWarn, now, actions, [&] {
      return "refused a worker on " + Printable(envelope.hello().host()) + " pid " +
             std::to_string(envelope.hello().pid()) + ": " + reason;
    });
    Refuse(peer, reason, now, actions);
    return actions;
  }
  if (envelope.has_hello()) {
    if (workers_.contains(peer)) Lose(peer, "said hello again", now, actions);
    Worker& worker = workers_[peer];
    worker.name = Printable(envelope.hello().host()) + ":" + std::to_string(envelope.hello().pid());
    worker.credit = std::clamp(envelope.hello().credit(), 1U, kMaxCredit);
    worker.last_heard = now;
    worker.last_sent = now;
    for (std::uint32_t i = 0; i < worker.credit; ++i) ready_.push_back(peer);
    pb::Envelope welcome;
    welcome.mutable_welcome()->set_sweep_id(config_.sweep_id);
    welcome.mutable_welcome()->set_epoch(config_.epoch);
    welcome.mutable_welcome()->set_heartbeat_interval_s(config_.heartbeat_interval_s);
    Send(peer, welcome, now, actions);
    LogAbout(peer, LogLevel::kInfo, now, actions, [&] {
      return "worker " + worker.name + " joined (credit " + std::to_string(worker.credit) +
             (key_name.empty() ? std::string() : ", key " + Printable(key_name)) + "); " +
             std::to_string(workers_.size()) + " workers";
    });
    return actions;
  }

  const bool known = workers_.contains(peer);
  if (known) workers_.at(peer).last_heard = now;
  if (envelope.has_result()) HandleResult(peer, envelope.result(), now, source, actions);
  if (!known) {
    // A worker of a previous master: ask it to introduce itself.
    pb::Envelope reset;
    reset.mutable_reset();
    Send(peer, reset, now, actions);
  }
  return actions;
}

void DispatcherCore::HandleResult(const std::string& peer, const pb::EvaluationResult& result,
                                  Clock::time_point now, JobSource& source,
                                  DispatcherActions& actions) {
  const Key key = KeyOf(result.key());
  // A worker of an earlier master (or another sweep) may still be answering its jobs.
  if (result.sweep_id() != config_.sweep_id || result.epoch() != config_.epoch) {
    ++counters_.stale;
    return;
  }
  // Only the worker that holds this attempt of the job may answer it.
  auto worker = workers_.find(peer);
  auto held = worker == workers_.end() ? decltype(worker->second.outstanding)::iterator()
                                       : worker->second.outstanding.find(key);
  if (worker == workers_.end() || held == worker->second.outstanding.end() ||
      held->second.attempt != result.attempt()) {
    ++counters_.unsolicited;
    LogAbout(peer, LogLevel::kWarn, now, actions, [&] {
      return "dropped a result of job " + key.Name() + " attempt " +
             std::to_string(result.attempt()) + " from " +
             (worker == workers_.end() ? "an unknown peer" : worker->second.name) +
             ", which does not hold it";
    });
    return;
  }
  const Clock::duration job_time = now - held->second.sent;
  worker->second.outstanding.erase(held);
  ready_.push_back(peer);  // Credit comes back.
  auto flight = in_flight_.find(key);
  if (flight == in_flight_.end()) {
    ++counters_.duplicates;
    return;
  }
  flight->second.holders.erase(peer);
  if (flight->second.verify) {
    HandleAnswer(peer, key, flight->second, result, now, source, actions);
    return;
  }
  const ResultVerdict verdict = source.Accept(result, ResultOrigin{peer, false});
  if (verdict.faulty) {
    RefuseFaulty(peer, key, flight->second, result, verdict.reason, now, actions);
    return;
  }
  Timed(peer, flight->second, job_time);
  Answered(peer, key);
}

void DispatcherCore::RefuseFaulty(const std::string& peer, const Key& key, InFlight& flight,
                                  const pb::EvaluationResult& result, const std::string& reason,
                                  Clock::time_point now, DispatcherActions& actions) {
  ++counters_.faulty;
  flight.avoid.insert(peer);
  if (flight.holders.empty()) retry_.push_front(key);
  LogAbout(peer, LogLevel::kWarn, now, actions, [&] {
    return "dropped an impossible result of job " + key.Name() + " from worker " +
           workers_.at(peer).name + ": " + Printable(reason, 200) +
           "; the job goes to another worker";
  });
  pb::Envelope fault;
  *fault.mutable_fault()->mutable_key() = result.key();
  fault.mutable_fault()->set_attempt(result.attempt());
  fault.mutable_fault()->set_reason(reason);
  Send(peer, fault, now, actions);
}

void DispatcherCore::Timed(const std::string& peer, InFlight& flight, Clock::duration job_time) {
  job_times_s_.push_back(std::chrono::duration<double>(job_time).count());
  if (job_times_s_.size() > kJobTimesKept) job_times_s_.pop_front();
  if (flight.backed_up.empty() || flight.backed_up == peer) return;
  if (!flight.holders.contains(flight.backed_up)) return;  // It had answered, or was lost.
  // The backup won: its straggling holder is given fewer jobs until it answers one first.
  ++counters_.backups_won;
  if (auto w = workers_.find(flight.backed_up);
      w != workers_.end() && w->second.misses + 1 < w->second.credit) {
    ++w->second.misses;
  }
}

void DispatcherCore::Answered(const std::string& peer, const Key& key) {
  if (auto worker = workers_.find(peer); worker != workers_.end() && worker->second.misses > 0) {
    // A good answer earns back a credit that missed deadlines cost.
    --worker->second.misses;
    ready_.push_back(peer);
  }
  in_flight_.erase(key);
  ++counters_.results;
}

void DispatcherCore::HandleAnswer(const std::string& peer, const Key& key, InFlight& flight,
                                  const pb::EvaluationResult& result, Clock::time_point now,
                                  JobSource& source, DispatcherActions& actions) {
  if (const ResultVerdict check = source.Check(result); check.faulty) {
    RefuseFaulty(peer, key, flight, result, check.reason, now, actions);
    return;
  }
  flight.avoid.insert(peer);  // Each worker answers a verified job once.
  flight.votes.Add(peer, result);
  std::optional<Agreement> agreed = flight.votes.Agreed();
  if (!agreed) {
    // Another worker must answer; a second answer unlike the first calls for a third.
    if (flight.votes.size() >= 2) {
      ++counters_.disagreements;
      LogAbout(peer, LogLevel::kWarn, now, actions, [&] {
        return "workers disagree on job " + key.Name() + " (" +
               std::to_string(flight.votes.size()) + " answers); asking another";
      });
    }
    if (flight.holders.empty()) retry_.push_front(key);
    return;
  }
  const ResultVerdict verdict =
      source.Accept(agreed->result, ResultOrigin{std::move(agreed->worker), true});
  if (verdict.faulty) {
    // Two workers agree on an impossible result: neither answer counts.
    flight.votes.Clear();
    RefuseFaulty(peer, key, flight, result, verdict.reason, now, actions);
    return;
  }
  ++counters_.verified;
  Answered(peer, key);  // Erases the flight.
  for (const std::string& worker : agreed->contradicted) {
    Quarantine(worker, key, now, source, actions);
  }
}

void DispatcherCore::Quarantine(const std::string& peer, const Key& key, Clock::time_point now,
                                JobSource& source, DispatcherActions& actions) {
  if (!quarantined_.insert(peer).second) return;
  ++counters_.quarantined;
  const auto worker = workers_.find(peer);
  const std::string name = worker == workers_.end() ? "(gone)" : worker->second.name;
  actions.log.push_back(
      {LogLevel::kError, "quarantined worker " + name + " for the rest of the sweep: two other " +
                             "workers contradicted its answer to job " + key.Name() +
                             "; its unverified results still open are evaluated again"});
  // Its answers to jobs still being verified no longer count.
  for (auto& [k, flight] : in_flight_) {
    if (!flight.votes.Forget(peer)) continue;
    if (flight.holders.empty() && std::find(retry_.begin(), retry_.end(), k) == retry_.end()) {
      retry_.push_front(k);
    }
  }
  if (worker != workers_.end()) {
    Refuse(peer, kQuarantinedReason, now, actions);
    Lose(peer, "is quarantined", now, actions);
  }
  source.Quarantined(peer);
}

std::optional<DispatcherCore::Key> DispatcherCore::TakeRetry(const std::string& peer) {
  for (auto it = retry_.begin(); it != retry_.end();) {
    const auto flight = in_flight_.find(*it);
    if (flight == in_flight_.end()) {  // Answered in the meantime.
      it = retry_.erase(it);
      continue;
    }
    const InFlight& f = flight->second;
    // A job this peer failed waits for another worker, if one that has not failed it is alive.
    const auto another_may = [&] {
      return std::any_of(workers_.begin(), workers_.end(), [&](const auto& w) {
        return w.first != peer && !f.avoid.contains(w.first);
      });
    };
    // A worker never answers a verified job twice, even when no other could.
    if (f.holders.contains(peer) || f.votes.AnsweredBy(peer) ||
        (f.avoid.contains(peer) && another_may())) {
      ++it;
      continue;
    }
    const Key key = *it;
    retry_.erase(it);
    return key;
  }
  return std::nullopt;
}

DispatcherActions DispatcherCore::Tick(Clock::time_point now, JobSource& source) {
  DispatcherActions actions;
  Expire(now, actions);
  Dispatch(now, source, actions);
  CheckVerificationWait(actions);
  return actions;
}

DispatcherActions DispatcherCore::Unreachable(std::string_view peer, const char* why,
                                              Clock::time_point now, JobSource& source) {
  DispatcherActions actions;
  Lose(std::string(peer), why, now, actions);
  Dispatch(now, source, actions);
  CheckVerificationWait(actions);
  return actions;
}

void DispatcherCore::Dispatch(Clock::time_point now, JobSource& source,
                              DispatcherActions& actions) {
  // Each free credit in turn; one that has nothing it may take goes to the back of the line,
  // so that a job only another worker may take still reaches that worker.
  std::size_t untried = ready_.size();
  while (!ready_.empty() && untried > 0) {
    const std::string peer = ready_.front();
    auto worker = workers_.find(peer);
    if (worker == workers_.end() ||
        worker->second.outstanding.size() >= worker->second.usable_credit()) {
      ready_.pop_front();  // A lost worker, or credit already used.
      untried = std::min(untried, ready_.size());
      continue;
    }
    // Jobs to send again come first.
    if (std::optional<Key> key = TakeRetry(peer)) {
      ready_.pop_front();
      SendJob(peer, *key, in_flight_.at(*key), SendKind::kResend, now, actions);
      untried = ready_.size();
      continue;
    }
    std::optional<OutgoingJob> job = source.NextJob();
    if (!job) {
      // Nothing new: an idle credit backs up a job that is out too long.
      if (std::optional<Key> key = TakeBackup(peer, now)) {
        ready_.pop_front();
        SendJob(peer, *key, in_flight_.at(*key), SendKind::kBackup, now, actions);
        untried = ready_.size();
        continue;
      }
      if (retry_.empty()) return;
      ready_.pop_front();
      ready_.push_back(peer);
      --untried;
      continue;
    }
    const Key key{job->run, job->generation, job->individual};
    InFlight& flight = in_flight_[key];
    flight.job = std::move(job->job);
    flight.attempt = 0;
    flight.verify = job->verify;
    ready_.pop_front();
    SendJob(peer, key, flight, SendKind::kFirst, now, actions);
    untried = ready_.size();
  }
}

std::optional<DispatcherCore::Key> DispatcherCore::TakeBackup(const std::string& peer,
                                                              Clock::time_point now) {
  if (config_.backup_after <= 0.0 || job_times_s_.size() < kJobTimesNeeded) return std::nullopt;
  std::vector<double> times(job_times_s_.begin(), job_times_s_.end());
  std::nth_element(times.begin(), times.begin() + static_cast<std::ptrdiff_t>(times.size() / 2),
                   times.end());
  const auto patience = std::chrono::duration_cast<Clock::duration>(
      Seconds(config_.backup_after * times[times.size() / 2]));
  std::optional<Key> oldest;
  InFlight* oldest_flight = nullptr;
  for (auto& [key, flight] : in_flight_) {
    // A verified job goes to two workers anyway; a backup is no verification.
    if (flight.verify || flight.holders.size() != 1 || !flight.backed_up.empty()) continue;
    if (flight.holders.contains(peer) || flight.avoid.contains(peer)) continue;
    if (now - flight.sent < patience) continue;
    if (!oldest_flight || flight.sent < oldest_flight->sent) {
      oldest = key;
      oldest_flight = &flight;
    }
  }
  if (oldest_flight) oldest_flight->backed_up = oldest_flight->holders.begin()->first;
  return oldest;
}

void DispatcherCore::SendJob(const std::string& peer, const Key& key, InFlight& flight,
                             SendKind kind, Clock::time_point now, DispatcherActions& actions) {
  if (kind != SendKind::kFirst) ++flight.attempt;
  if (kind == SendKind::kResend) ++counters_.resent;
  if (kind == SendKind::kBackup) ++counters_.backups;
  flight.holders[peer] = flight.attempt;
  flight.sent = now;
  flight.deadline =
      now + std::chrono::duration_cast<Clock::duration>(Seconds(config_.job_deadline_s));
  Worker& worker = workers_.at(peer);
  worker.outstanding[key] = Holding{flight.attempt, now};
  worker.last_sent = now;
  ++counters_.jobs_sent;
  actions.send.push_back(
      {peer, EncodeJobEnvelope(flight.job, config_.sweep_id, config_.epoch, flight.attempt),
       "cannot be reached"});
}

void DispatcherCore::Expire(Clock::time_point now, DispatcherActions& actions) {
  // Checking every few tens of milliseconds is enough for beats of a second or more.
  if (now - last_expire_ < std::chrono::milliseconds(20)) return;
  last_expire_ = now;
  const auto silence = Seconds(config_.heartbeat_interval_s * config_.missed_beats);
  std::vector<std::string> lost;
  for (auto& [peer, worker] : workers_) {
    if (now - worker.last_heard > silence) {
      lost.push_back(peer);
    } else if (now - worker.last_sent >= Seconds(config_.heartbeat_interval_s)) {
      pb::Envelope beat;
      beat.mutable_heartbeat();
      Send(peer, beat, now, actions, "fell silent");
    }
  }
  for (const std::string& peer : lost) Lose(peer, "fell silent", now, actions);
  for (auto& [key, flight] : in_flight_) {
    if (flight.deadline < now) {
      actions.log.push_back(
          {LogLevel::kDebug, "job " + key.Name() + " passed its deadline; sending it again"});
      // Its holders lose a credit each until they answer, and it goes to someone else.
      for (const auto& [holder, attempt] : flight.holders) {
        ++counters_.deadlines_missed;
        flight.avoid.insert(holder);
        if (auto w = workers_.find(holder); w != workers_.end()) ++w->second.misses;
      }
      flight.deadline =
          now + std::chrono::duration_cast<Clock::duration>(Seconds(config_.job_deadline_s));
      retry_.push_back(key);
    }
  }
}

void DispatcherCore::Lose(const std::string& peer, const char* why, Clock::time_point now,
                          DispatcherActions& actions) {
  auto it = workers_.find(peer);
  if (it == workers_.end()) return;
  std::size_t requeued = 0;
  for (const auto& [key, attempt] : it->second.outstanding) {
    auto flight = in_flight_.find(key);
    if (flight == in_flight_.end()) continue;
    flight->second.holders.erase(peer);
    if (flight->second.holders.empty()) {
      retry_.push_front(key);
      ++requeued;
    }
  }
  ++counters_.workers_lost;
  LogAbout(peer, LogLevel::kWarn, now, actions, [&] {
    return "worker " + it->second.name + " " + why + "; " + std::to_string(requeued) +
           " of its jobs go back to the queue; " + std::to_string(workers_.size() - 1) +
           " workers left";
  });
  workers_.erase(it);
}

void DispatcherCore::CheckVerificationWait(DispatcherActions& actions) {
  VerificationWait wait;
  for (const auto& entry : in_flight_) {
    const auto& flight = entry.second;  // Named, not bound: a lambda below captures it.
    if (!flight.verify || !flight.holders.empty()) continue;
    const bool someone_may = std::any_of(workers_.begin(), workers_.end(), [&](const auto& w) {
      return !flight.votes.AnsweredBy(w.first);
    });
    if (someone_may) continue;
    ++wait.jobs;
    wait.more_workers = std::max(wait.more_workers, flight.votes.MoreWorkersNeeded());
  }
  if (wait.jobs > 0 && wait_.jobs == 0) {
    actions.log.push_back(
        {LogLevel::kWarn, std::to_string(wait.jobs) + " jobs to verify wait for " +
                              std::to_string(wait.more_workers) + " more workers: each of the " +
                              std::to_string(workers_.size()) +
                              " connected has answered them, and a verified answer needs two "
                              "workers that agree; they go on when one joins"});
  } else if (wait.jobs == 0 && wait_.jobs > 0) {
    actions.log.push_back({LogLevel::kInfo, "no job to verify waits for another worker any more"});
  }
  wait_ = wait;
}

DispatcherActions DispatcherCore::Goodbye(Clock::time_point now) {
  DispatcherActions actions;
  pb::Envelope goodbye;
  goodbye.mutable_goodbye();
  for (const auto& [peer, worker] : workers_) Send(peer, goodbye, now, actions);
  return actions;
}

}  // namespace ribo
