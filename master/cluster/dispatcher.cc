// The master's side of the protocol.
#include "master/cluster/dispatcher.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <vector>

#include "common/net/envelope.h"

namespace ribo {

namespace pb = ::ribo::v1;

namespace {
std::chrono::duration<double> Seconds(double s) { return std::chrono::duration<double>(s); }

// What a quarantined worker is told, when quarantined and at every hello after.
constexpr char kQuarantinedReason[] = "quarantined: other workers contradicted its results";

// What a rate-limited line adds when lines before it were left out.
std::string LeftOut(std::uint64_t suppressed) {
  return suppressed ? " (" + std::to_string(suppressed) + " lines like it left out)" : "";
}

}  // namespace

Dispatcher::Dispatcher(zmq::context_t& context, const std::string& endpoint,
                       DispatcherConfig config)
    : config_(std::move(config)), socket_(context, zmq::socket_type::router) {
  if (config_.curve) {
    // The handler first: a socket that binds before it exists admits everyone.
    zap_.emplace(context, config_.curve->authorized);
    socket_.set(zmq::sockopt::curve_server, 1);
    socket_.set(zmq::sockopt::curve_secretkey, config_.curve->server.secret_key);
    socket_.set(zmq::sockopt::zap_domain, "ribo");
  }
  socket_.set(zmq::sockopt::linger, 0);
  socket_.set(zmq::sockopt::router_mandatory, 1);
  socket_.set(zmq::sockopt::sndhwm, 100000);
  socket_.set(zmq::sockopt::rcvhwm, 100000);
  // libzmq drops the connection of a peer that sends more.
  socket_.set(zmq::sockopt::maxmsgsize, static_cast<std::int64_t>(kMaxMessageBytes));
  socket_.bind(endpoint);
  endpoint_ = socket_.get(zmq::sockopt::last_endpoint);
}

void Dispatcher::Poll(std::chrono::milliseconds timeout, JobSource& source) {
  zmq::pollitem_t items[] = {{socket_.handle(), 0, ZMQ_POLLIN, 0},
                             {zap_ ? zap_->socket().handle() : nullptr, 0, ZMQ_POLLIN, 0}};
  try {
    zmq::poll(items, zap_ ? 2 : 1, timeout);
  } catch (const zmq::error_t& e) {
    if (e.num() != EINTR) throw;
    return;  // A signal: the caller decides whether to go on.
  }
  // Authentication first: connecting workers wait on it, and it costs little.
  if (zap_ && (items[1].revents & ZMQ_POLLIN)) {
    zap_->HandlePending();
    counters_.keys_refused = zap_->counters().refused;
  }
  if (items[0].revents & ZMQ_POLLIN) Receive(source);
  Expire();
  Dispatch(source);
  CheckVerificationWait();
}

void Dispatcher::CheckVerificationWait() {
  VerificationWait wait;
  for (const auto& [key, flight] : in_flight_) {
    if (!flight.verify || !flight.holders.empty()) continue;
    const bool someone_may = std::any_of(workers_.begin(), workers_.end(), [&](const auto& w) {
      return !flight.AnsweredBy(w.first);
    });
    if (someone_may) continue;
    // Two answers that agree are needed; after a disagreement, one more than there are.
    const std::size_t needed = flight.answers.size() < 2 ? 2 : flight.answers.size() + 1;
    ++wait.jobs;
    wait.more_workers = std::max(wait.more_workers, needed - flight.answers.size());
  }
  if (wait.jobs > 0 && wait_.jobs == 0) {
    spdlog::warn(
        "{} jobs to verify wait for {} more workers: each of the {} connected has answered them, "
        "and a verified answer needs two workers that agree; they go on when one joins",
        wait.jobs, wait.more_workers, workers_.size());
  } else if (wait.jobs == 0 && wait_.jobs > 0) {
    spdlog::info("no job to verify waits for another worker any more");
  }
  wait_ = wait;
}

void Dispatcher::Receive(JobSource& source) {
  // Drain what has arrived, so that one poll serves many results at high rates.
  for (int budget = 10000; budget > 0; --budget) {
    std::vector<zmq::message_t> frames;
    for (;;) {
      zmq::message_t frame;
      if (!socket_.recv(frame, zmq::recv_flags::dontwait)) break;
      const bool more = frame.more();
      frames.push_back(std::move(frame));
      if (!more) break;
    }
    if (frames.empty()) return;
    if (frames.size() != 2) {
      ++counters_.malformed;
      if (MayLog(frames[0].to_string())) {
        spdlog::warn("dropped a message of {} frames (expected 2){}", frames.size(),
                     LeftOut(log_suppressed_));
      }
      continue;
    }
    // Under CURVE, libzmq labels each message with the name the ZAP handler gave its key.
    std::string_view key_name;
    if (zap_) {
      try {
        key_name = frames[1].gets("User-Id");
      } catch (const zmq::error_t&) {
      }
    }
    Handle(frames[0].to_string(), frames[1].to_string_view(), key_name, source);
  }
}

void Dispatcher::Handle(const std::string& peer, std::string_view bytes, std::string_view key_name,
                        JobSource& source) {
  struct ResetArena {
    ReusableArena& arena;
    ~ResetArena() { arena.Reset(); }
  } arena_guard{arena_};
  pb::Envelope& envelope = *google::protobuf::Arena::CreateMessage<pb::Envelope>(arena_.get());
  if (Status decoded = DecodeEnvelopeInto(bytes, &envelope); !decoded) {
    ++counters_.malformed;
    if (MayLog(peer)) {
      spdlog::warn("dropped a message: {} ({} so far){}", decoded.error(), counters_.malformed,
                   LeftOut(log_suppressed_));
    }
    return;
  }
  if (envelope.protocol_version() != kProtocolVersion) {
    ++counters_.refused;
    const std::string reason = "protocol version " + std::to_string(envelope.protocol_version()) +
                               " is not this master's " + std::to_string(kProtocolVersion);
    if (MayLog(peer)) {
      spdlog::warn("refused a worker{}: {}{}",
                   envelope.has_hello() ? " on " + Printable(envelope.hello().host()) + " pid " +
                                              std::to_string(envelope.hello().pid())
                                        : std::string(),
                   reason, LeftOut(log_suppressed_));
    }
    pb::Envelope refusal;
    refusal.mutable_refusal()->set_reason(reason);
    Send(peer, refusal);
    return;
  }

  const auto now = config_.clock();
  if (quarantined_.contains(peer)) {
    ++counters_.refused;
    pb::Envelope refusal;
    refusal.mutable_refusal()->set_reason(kQuarantinedReason);
    Send(peer, refusal);
    return;
  }
  if (envelope.has_hello()) {
    if (workers_.contains(peer)) Lose(peer, "said hello again");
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
    Send(peer, welcome);
    if (MayLog(peer)) {
      spdlog::info("worker {} joined (credit {}{}); {} workers{}", worker.name, worker.credit,
                   key_name.empty() ? std::string() : ", key " + Printable(key_name),
                   workers_.size(), LeftOut(log_suppressed_));
    }
    return;
  }

  auto it = workers_.find(peer);
  if (it != workers_.end()) it->second.last_heard = now;
  if (envelope.has_result()) HandleResult(peer, envelope.result(), source);
  if (it == workers_.end()) {
    // A worker of a previous master: ask it to introduce itself.
    pb::Envelope reset;
    reset.mutable_reset();
    Send(peer, reset);
  }
}

void Dispatcher::HandleResult(const std::string& peer, const pb::EvaluationResult& result,
                              JobSource& source) {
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
    if (MayLog(peer)) {
      spdlog::warn("dropped a result of job {} attempt {} from {}, which does not hold it{}",
                   key.Name(), result.attempt(),
                   worker == workers_.end() ? "an unknown peer" : worker->second.name,
                   LeftOut(log_suppressed_));
    }
    return;
  }
  const Clock::duration job_time = config_.clock() - held->second.sent;
  worker->second.outstanding.erase(held);
  ready_.push_back(peer);  // Credit comes back.
  auto flight = in_flight_.find(key);
  if (flight == in_flight_.end()) {
    ++counters_.duplicates;
    return;
  }
  flight->second.holders.erase(peer);
  if (flight->second.verify) {
    HandleAnswer(peer, key, flight->second, result, source);
    return;
  }
  const ResultVerdict verdict = source.Accept(result, ResultOrigin{peer, false});
  if (verdict.faulty) {
    RefuseFaulty(peer, key, flight->second, result, verdict.reason);
    return;
  }
  Timed(peer, flight->second, job_time);
  Answered(peer, key);
}

void Dispatcher::RefuseFaulty(const std::string& peer, const Key& key, InFlight& flight,
                              const pb::EvaluationResult& result, const std::string& reason) {
  ++counters_.faulty;
  flight.avoid.insert(peer);
  if (flight.holders.empty()) retry_.push_front(key);
  if (MayLog(peer)) {
    spdlog::warn(
        "dropped an impossible result of job {} from worker {}: {}; the job goes to another "
        "worker{}",
        key.Name(), workers_.at(peer).name, Printable(reason, 200), LeftOut(log_suppressed_));
  }
  pb::Envelope fault;
  *fault.mutable_fault()->mutable_key() = result.key();
  fault.mutable_fault()->set_attempt(result.attempt());
  fault.mutable_fault()->set_reason(reason);
  Send(peer, fault);
}

void Dispatcher::Timed(const std::string& peer, InFlight& flight, Clock::duration job_time) {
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

void Dispatcher::Answered(const std::string& peer, const Key& key) {
  if (auto worker = workers_.find(peer); worker != workers_.end() && worker->second.misses > 0) {
    // A good answer earns back a credit that missed deadlines cost.
    --worker->second.misses;
    ready_.push_back(peer);
  }
  in_flight_.erase(key);
  ++counters_.results;
}

bool Dispatcher::InFlight::AnsweredBy(const std::string& peer) const {
  return std::any_of(answers.begin(), answers.end(),
                     [&](const Answer& answer) { return answer.worker == peer; });
}

void Dispatcher::HandleAnswer(const std::string& peer, const Key& key, InFlight& flight,
                              const pb::EvaluationResult& result, JobSource& source) {
  if (const ResultVerdict check = source.Check(result); check.faulty) {
    RefuseFaulty(peer, key, flight, result, check.reason);
    return;
  }
  // The outcome alone: the attempt and the time taken differ between honest workers.
  pb::EvaluationResult outcome = result;
  outcome.clear_attempt();
  outcome.clear_compute_time_s();
  flight.avoid.insert(peer);  // Each worker answers a verified job once.
  flight.answers.push_back({peer, outcome.SerializeAsString(), result});

  const InFlight::Answer* agreed = nullptr;
  for (std::size_t i = 0; i < flight.answers.size() && !agreed; ++i) {
    for (std::size_t j = i + 1; j < flight.answers.size(); ++j) {
      if (flight.answers[i].outcome == flight.answers[j].outcome) {
        agreed = &flight.answers[i];
        break;
      }
    }
  }
  if (!agreed) {
    // Another worker must answer; a second answer unlike the first calls for a third.
    if (flight.answers.size() >= 2) {
      ++counters_.disagreements;
      if (MayLog(peer)) {
        spdlog::warn("workers disagree on job {} ({} answers); asking another{}", key.Name(),
                     flight.answers.size(), LeftOut(log_suppressed_));
      }
    }
    if (flight.holders.empty()) retry_.push_front(key);
    return;
  }
  std::vector<std::string> contradicted;
  for (const InFlight::Answer& answer : flight.answers) {
    if (answer.outcome != agreed->outcome) contradicted.push_back(answer.worker);
  }
  pb::EvaluationResult accepted = agreed->result;
  // What the job cost is the time of every answer to it.
  double seconds = 0.0;
  for (const InFlight::Answer& answer : flight.answers) {
    if (std::isfinite(answer.result.compute_time_s())) seconds += answer.result.compute_time_s();
  }
  accepted.set_compute_time_s(seconds);
  const ResultOrigin origin{agreed->worker, true};
  const ResultVerdict verdict = source.Accept(accepted, origin);
  if (verdict.faulty) {
    // Two workers agree on an impossible result: neither answer counts.
    flight.answers.clear();
    RefuseFaulty(peer, key, flight, result, verdict.reason);
    return;
  }
  ++counters_.verified;
  Answered(peer, key);  // Erases the flight.
  for (const std::string& worker : contradicted) Quarantine(worker, key, source);
}

void Dispatcher::Quarantine(const std::string& peer, const Key& key, JobSource& source) {
  if (!quarantined_.insert(peer).second) return;
  ++counters_.quarantined;
  const auto worker = workers_.find(peer);
  const std::string name = worker == workers_.end() ? "(gone)" : worker->second.name;
  spdlog::error(
      "quarantined worker {} for the rest of the sweep: two other workers contradicted its "
      "answer to job {}; its unverified results still open are evaluated again",
      name, key.Name());
  // Its answers to jobs still being verified no longer count.
  for (auto& [k, flight] : in_flight_) {
    const auto kept = std::remove_if(flight.answers.begin(), flight.answers.end(),
                                     [&](const auto& answer) { return answer.worker == peer; });
    if (kept == flight.answers.end()) continue;
    flight.answers.erase(kept, flight.answers.end());
    if (flight.holders.empty() && std::find(retry_.begin(), retry_.end(), k) == retry_.end()) {
      retry_.push_front(k);
    }
  }
  if (worker != workers_.end()) {
    pb::Envelope refusal;
    refusal.mutable_refusal()->set_reason(kQuarantinedReason);
    Send(peer, refusal);
    Lose(peer, "is quarantined");
  }
  source.Quarantined(peer);
}

std::optional<Dispatcher::Key> Dispatcher::TakeRetry(const std::string& peer) {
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
    if (f.holders.contains(peer) || f.AnsweredBy(peer) ||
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

void Dispatcher::Dispatch(JobSource& source) {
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
      SendJob(peer, *key, in_flight_.at(*key), SendKind::kResend);
      untried = ready_.size();
      continue;
    }
    std::optional<OutgoingJob> job = source.NextJob();
    if (!job) {
      // Nothing new: an idle credit backs up a job that is out too long.
      if (std::optional<Key> key = TakeBackup(peer)) {
        ready_.pop_front();
        SendJob(peer, *key, in_flight_.at(*key), SendKind::kBackup);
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
    SendJob(peer, key, flight, SendKind::kFirst);
    untried = ready_.size();
  }
}

std::optional<Dispatcher::Key> Dispatcher::TakeBackup(const std::string& peer) {
  if (config_.backup_after <= 0.0 || job_times_s_.size() < kJobTimesNeeded) return std::nullopt;
  std::vector<double> times(job_times_s_.begin(), job_times_s_.end());
  std::nth_element(times.begin(), times.begin() + static_cast<std::ptrdiff_t>(times.size() / 2),
                   times.end());
  const auto patience = std::chrono::duration_cast<Clock::duration>(
      Seconds(config_.backup_after * times[times.size() / 2]));
  const auto now = config_.clock();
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

void Dispatcher::SendJob(const std::string& peer, const Key& key, InFlight& flight, SendKind kind) {
  if (kind != SendKind::kFirst) ++flight.attempt;
  if (kind == SendKind::kResend) ++counters_.resent;
  if (kind == SendKind::kBackup) ++counters_.backups;
  const auto now = config_.clock();
  flight.holders[peer] = flight.attempt;
  flight.sent = now;
  flight.deadline =
      now + std::chrono::duration_cast<Clock::duration>(Seconds(config_.job_deadline_s));
  workers_.at(peer).outstanding[key] = Holding{flight.attempt, now};
  ++counters_.jobs_sent;
  const std::string bytes =
      EncodeJobEnvelope(flight.job, config_.sweep_id, config_.epoch, flight.attempt);
  if (!SendBytes(peer, bytes)) Lose(peer, "cannot be reached");
}

void Dispatcher::Expire() {
  const auto now = config_.clock();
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
      if (!Send(peer, beat)) lost.push_back(peer);
    }
  }
  for (const std::string& peer : lost) Lose(peer, "fell silent");
  for (auto& [key, flight] : in_flight_) {
    if (flight.deadline < now) {
      spdlog::debug("job {} passed its deadline; sending it again", key.Name());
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

void Dispatcher::Lose(const std::string& peer, const char* why) {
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
  if (MayLog(peer)) {
    spdlog::warn("worker {} {}; {} of its jobs go back to the queue; {} workers left{}",
                 it->second.name, why, requeued, workers_.size() - 1, LeftOut(log_suppressed_));
  }
  workers_.erase(it);
}

bool Dispatcher::Send(const std::string& peer, pb::Envelope& envelope) {
  return SendBytes(peer, EncodeEnvelope(envelope));
}

bool Dispatcher::SendBytes(const std::string& peer, const std::string& bytes) {
  try {
    if (!socket_.send(zmq::buffer(peer), zmq::send_flags::sndmore | zmq::send_flags::dontwait)) {
      return false;
    }
    if (!socket_.send(zmq::buffer(bytes), zmq::send_flags::dontwait)) return false;
  } catch (const zmq::error_t&) {
    return false;  // EHOSTUNREACH: the peer is gone.
  }
  if (auto it = workers_.find(peer); it != workers_.end()) it->second.last_sent = config_.clock();
  return true;
}

bool Dispatcher::MayLog(const std::string& peer) {
  if (log_limiter_.Allow(peer, config_.clock(), &log_suppressed_)) return true;
  ++counters_.log_lines_suppressed;
  return false;
}

void Dispatcher::SayGoodbye() {
  pb::Envelope goodbye;
  goodbye.mutable_goodbye();
  for (const auto& [peer, worker] : workers_) Send(peer, goodbye);
}

}  // namespace ribo
