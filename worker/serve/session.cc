// The worker's protocol state machine.
#include "worker/serve/session.h"

#include <algorithm>
#include <cstdio>
#include <utility>

#include "common/cli/exit_status.h"
#include "common/net/envelope.h"
#include "common/util/seconds.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;

}  // namespace

WorkerSession::WorkerSession(SessionConfig config)
    : config_(std::move(config)),
      heartbeat_s_(config_.heartbeat_interval_s),
      backoff_s_(config_.min_backoff_s) {}

void WorkerSession::Send(pb::Envelope envelope, Clock::time_point now, SessionActions& actions) {
  actions.send.push_back(EncodeEnvelope(std::move(envelope)));
  last_sent_ = now;
}

void WorkerSession::Warn(std::string text, Clock::time_point now, SessionActions& actions) {
  std::uint64_t left_out = 0;
  if (!limiter_.Allow("master", now, &left_out)) return;
  text += LeftOutNote(left_out);
  actions.log.push_back({LogLevel::kWarn, std::move(text)});
}

SessionActions WorkerSession::Connect(Clock::time_point now) {
  SessionActions actions;
  welcomed_ = false;
  heartbeat_s_ = config_.heartbeat_interval_s;
  last_heard_ = now;
  pb::Envelope hello;
  hello.mutable_hello()->set_credit(config_.credit);
  hello.mutable_hello()->set_host(config_.host);
  hello.mutable_hello()->set_pid(config_.pid);
  hello.mutable_hello()->set_model_version(kModelVersion);
  Send(std::move(hello), now, actions);
  return actions;
}

SessionActions WorkerSession::Receive(std::string_view bytes, Clock::time_point now) {
  SessionActions actions;
  last_heard_ = now;
  Result<pb::Envelope> envelope = DecodeEnvelope(bytes);
  if (!envelope) {
    ++malformed_;
    Warn("dropped a message from the master: " + envelope.error() + " (" +
             std::to_string(malformed_) + " so far)",
         now, actions);
    return actions;
  }
  if (envelope->protocol_version() != kProtocolVersion) {
    actions.log.push_back({LogLevel::kError, "the master speaks protocol version " +
                                                 std::to_string(envelope->protocol_version()) +
                                                 ", this worker " +
                                                 std::to_string(kProtocolVersion) + "; exiting"});
    actions.exit = kExitRefused;
    return actions;
  }
  switch (envelope->body_case()) {
    case pb::Envelope::kWelcome:
      welcomed_ = true;
      after_goodbye_ = false;
      if (envelope->welcome().heartbeat_interval_s() > 0) {
        heartbeat_s_ = envelope->welcome().heartbeat_interval_s();
      }
      backoff_s_ = config_.min_backoff_s;
      actions.log.push_back(
          {LogLevel::kInfo, "serving sweep " + Printable(envelope->welcome().sweep_id()) +
                                " (master epoch " + std::to_string(envelope->welcome().epoch()) +
                                ")"});
      break;
    case pb::Envelope::kRefusal:
      actions.log.push_back({LogLevel::kError, "refused by the master: " +
                                                   Printable(envelope->refusal().reason(), 200)});
      actions.exit = kExitRefused;
      break;
    case pb::Envelope::kJob:
      // Jobs before the Welcome belong to no sweep this worker joined.
      if (welcomed_) actions.evaluate.push_back(std::move(*envelope->mutable_job()));
      break;
    case pb::Envelope::kFault: {
      const pb::Fault& fault = envelope->fault();
      Warn("the master refused this worker's result of run " + std::to_string(fault.key().run()) +
               " generation " + std::to_string(fault.key().generation()) + " individual " +
               std::to_string(fault.key().individual()) + ": " + Printable(fault.reason(), 200),
           now, actions);
      break;
    }
    case pb::Envelope::kReset:
      actions.log.push_back(
          {LogLevel::kInfo,
           "the master does not know this worker (it restarted); saying hello again"});
      actions.clear_queue = true;
      actions.reconnect = true;
      backoff_s_ = 0;
      break;
    case pb::Envelope::kGoodbye:
      actions.clear_queue = true;
      if (config_.exit_on_goodbye) {
        actions.log.push_back({LogLevel::kInfo, "the master ended its sweep; exiting"});
        actions.exit = kExitDone;
      } else {
        actions.log.push_back({LogLevel::kInfo,
                               "the master ended its sweep; waiting for the next master at the "
                               "same endpoint (--wait-for-next-sweep)"});
        actions.reconnect = true;
        after_goodbye_ = true;
      }
      break;
    default:  // Heartbeats only prove the master alive; others are not for workers.
      break;
  }
  return actions;
}

SessionActions WorkerSession::Forward(std::string bytes, Clock::time_point now) {
  SessionActions actions;
  if (welcomed_) {
    actions.send.push_back(std::move(bytes));
    last_sent_ = now;
  }
  return actions;
}

SessionActions WorkerSession::JobDropped(Clock::time_point now) {
  SessionActions actions;
  Warn("dropped a job beyond this worker's credit of " + std::to_string(config_.credit), now,
       actions);
  return actions;
}

SessionActions WorkerSession::HandshakeFailed(bool auth, std::uint32_t value) {
  SessionActions actions;
  if (++failed_handshakes_ > 1) return actions;
  if (auth) {
    // A deliberate refusal, which retrying cannot change: exit 3, as for a protocol refusal.
    actions.log.push_back({LogLevel::kError, "the master refused this worker's key (ZAP status " +
                                                 std::to_string(value) + "): add its public key " +
                                                 config_.curve_public_key +
                                                 " to the master's --authorized-keys; exiting"});
    actions.exit = kExitRefused;
  } else {
    char hex[16];
    std::snprintf(hex, sizeof(hex), "%#x", value);
    actions.log.push_back(
        {LogLevel::kError, std::string("the CURVE handshake with the master failed (error ") + hex +
                               "): is --master-key the master's public key? retrying"});
  }
  return actions;
}

SessionActions WorkerSession::Tick(Clock::time_point now) {
  SessionActions actions;
  // Before the Welcome, a master that does not answer within the same grace is just as lost.
  const auto grace = Seconds(heartbeat_s_ * static_cast<double>(config_.missed_beats));
  if (now - last_heard_ > grace && after_goodbye_) {
    actions.reconnect = true;  // Waiting for the next master, as said at the goodbye.
    return actions;
  }
  if (now - last_heard_ > grace) {
    char seconds[32];
    std::snprintf(seconds, sizeof(seconds), "%.1f", grace.count());
    std::string text = std::string("no word from the master for ") + seconds + " s; reconnecting";
    if (!welcomed_) {
      text += config_.curve
                  ? " (with keys, check --master-key and that this worker's key is listed in the "
                    "master's --authorized-keys)"
                  : " (a master with keys needs --curve-secret and --master-key)";
    }
    actions.log.push_back({LogLevel::kWarn, std::move(text)});
    actions.clear_queue = true;
    actions.reconnect = true;
    return actions;
  }
  if (welcomed_ && now - last_sent_ >= Seconds(heartbeat_s_)) {
    pb::Envelope beat;
    beat.mutable_heartbeat();
    Send(std::move(beat), now, actions);
  }
  return actions;
}

double WorkerSession::NextBackoff() {
  const double wait = backoff_s_;
  backoff_s_ = std::clamp(backoff_s_ * 2, config_.min_backoff_s, config_.max_backoff_s);
  return wait;
}

}  // namespace ribo
