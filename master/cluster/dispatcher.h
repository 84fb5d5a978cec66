// Dispatcher: the master's socket. Binds a ROUTER (a CURVE server with a ZAP handler when
// given keys), reads each worker's messages, and does what DispatcherCore (dispatcher_core.h)
// says: welcomes, jobs, heartbeats, faults, refusals and the log. The protocol's rules (credit,
// deadlines, backups, verification, quarantine) are the core's; the socket, the clock and
// spdlog are this shell's.
#pragma once

#include <chrono>
#include <optional>
#include <string>
#include <zmq.hpp>

#include "common/net/curve_keys.h"
#include "master/cluster/dispatcher_core.h"
#include "master/cluster/zap_handler.h"

namespace ribo {

// The core's numbers, and the socket's keys.
struct DispatcherConfig : DispatcherCoreConfig {
  // Set: CURVE encryption, and only workers whose public keys are listed may connect.
  struct Curve {
    CurveKeyPair server;  // The master's key pair.
    AllowList authorized;
  };
  std::optional<Curve> curve;
};

class Dispatcher {
 public:
  // Binds `endpoint` (e.g. tcp://127.0.0.1:* picks a free port). Throws zmq::error_t when the
  // endpoint cannot be bound: a start-up failure for main to report.
  Dispatcher(zmq::context_t& context, const std::string& endpoint, DispatcherConfig config);

  // The bound endpoint, with the port resolved.
  const std::string& endpoint() const { return endpoint_; }

  // Waits up to `timeout` for messages, hands each to the core, then lets time pass in the core
  // (heartbeats, silent workers, late jobs, jobs for free credit). A signal ends the wait early
  // and skips the rest.
  void Poll(std::chrono::milliseconds timeout, JobSource& source);

  // Tells every worker the sweep is over.
  void SayGoodbye();

  std::size_t workers() const { return core_.workers(); }
  std::size_t jobs_in_flight() const { return core_.jobs_in_flight(); }
  // The core's counters, and the keys the ZAP handler refused.
  DispatcherCounters counters() const;
  // As of the last poll.
  const VerificationWait& verification_wait() const { return core_.verification_wait(); }

 private:
  using Clock = std::chrono::steady_clock;

  void Receive(JobSource& source);
  // Writes the log lines and sends the messages; a message the core marked `lost_if_unsent`
  // that cannot be sent loses its worker (DispatcherCore::Unreachable), whose further messages
  // in this batch are then not sent.
  void Apply(DispatcherActions actions, JobSource& source);
  // Whether the socket took `bytes` for `peer` (not when it is gone, or its queue is full).
  bool SendBytes(const std::string& peer, const std::string& bytes);

  std::optional<ZapHandler> zap_;  // Before the socket, which it authenticates.
  zmq::socket_t socket_;
  std::string endpoint_;
  DispatcherCore core_;
};

}  // namespace ribo
