// ZapHandler: the master's ZeroMQ authentication handler (ZAP, RFC 27). Under CURVE, libzmq asks
// it about every connecting worker's public key; it answers 200 for keys on the allow list and
// 400 for the rest. It serves inproc://zeromq.zap.01 without blocking: the dispatcher polls its
// socket with its own.
#pragma once

#include <cstdint>
#include <set>
#include <string>
#include <vector>
#include <zmq.hpp>

#include "common/net/curve_keys.h"

namespace ribo {

// The answer to one ZAP request.
struct ZapReply {
  std::string status_code;  // "200" accepted, "400" refused, "500" a malformed request.
  std::string status_text;
  std::string user_id;     // The key's name, when accepted.
  std::string public_key;  // Z85, when the request carried a CURVE key.
  std::string address;     // The peer's address, for logs.
};

// Decides a request given as its frames (version, request id, domain, address, identity,
// mechanism, credentials...). Pure.
ZapReply DecideZap(const AllowList& allowed, const std::vector<std::string>& frames);

struct ZapCounters {
  std::uint64_t accepted = 0;
  std::uint64_t refused = 0;
};

class ZapHandler {
 public:
  // Binds inproc://zeromq.zap.01 on `context`. Must exist before any socket of the context that
  // authenticates binds, or libzmq admits every peer. Throws zmq::error_t when another handler
  // holds the address.
  ZapHandler(zmq::context_t& context, AllowList allowed);

  zmq::socket_t& socket() { return socket_; }
  // Answers every request waiting, without blocking. Logs the first refusal of each key at
  // warning level (workers retry, so later ones are counted only).
  void HandlePending();
  const ZapCounters& counters() const { return counters_; }

 private:
  AllowList allowed_;
  zmq::socket_t socket_;
  ZapCounters counters_;
  std::set<std::string> refused_logged_;  // Keys whose refusal was logged.
};

}  // namespace ribo
