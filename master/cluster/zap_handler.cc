// The ZAP exchange over a REP socket.
#include "master/cluster/zap_handler.h"

#include <spdlog/spdlog.h>

namespace ribo {

ZapReply DecideZap(const AllowList& allowed, const std::vector<std::string>& frames) {
  ZapReply reply;
  if (frames.size() < 6 || frames[0] != "1.0") {
    reply.status_code = "500";
    reply.status_text = "malformed ZAP request";
    return reply;
  }
  reply.address = frames[3];
  const std::string& mechanism = frames[5];
  if (mechanism != "CURVE" || frames.size() != 7 || frames[6].size() != kBinaryKeyLength) {
    reply.status_code = "400";
    reply.status_text = "only CURVE clients are accepted";
    return reply;
  }
  reply.public_key = Z85FromBinaryKey(frames[6]);
  if (const AuthorizedKey* key = allowed.Find(reply.public_key)) {
    reply.status_code = "200";
    reply.status_text = "OK";
    reply.user_id = key->name;
    return reply;
  }
  reply.status_code = "400";
  reply.status_text = "public key not authorized";
  return reply;
}

ZapHandler::ZapHandler(zmq::context_t& context, AllowList allowed)
    : allowed_(std::move(allowed)), socket_(context, zmq::socket_type::rep) {
  socket_.set(zmq::sockopt::linger, 0);
  socket_.bind("inproc://zeromq.zap.01");
}

void ZapHandler::HandlePending() {
  for (;;) {
    std::vector<std::string> frames;
    for (;;) {
      zmq::message_t frame;
      if (!socket_.recv(frame, zmq::recv_flags::dontwait)) break;
      frames.push_back(frame.to_string());
      if (!frame.more()) break;
    }
    if (frames.empty()) return;
    const ZapReply reply = DecideZap(allowed_, frames);
    if (reply.status_code == "200") {
      ++counters_.accepted;
      spdlog::debug("accepted key {} ({}) from {}", reply.public_key, reply.user_id, reply.address);
    } else {
      ++counters_.refused;
      if (refused_logged_.insert(reply.public_key).second) {
        spdlog::warn(
            "refused a worker from {}: {}{}; add its .pub to --authorized-keys to let it in "
            "(further refusals of this key are counted, not logged)",
            reply.address.empty() ? "an unknown address" : reply.address, reply.status_text,
            reply.public_key.empty() ? "" : " (key " + reply.public_key + ")");
      }
    }
    // The reply: version, request id, status code, status text, user id, metadata.
    const std::string request_id = frames.size() > 1 ? frames[1] : "";
    const std::string parts[] = {"1.0",         request_id, reply.status_code, reply.status_text,
                                 reply.user_id, ""};
    for (std::size_t i = 0; i < std::size(parts); ++i) {
      socket_.send(zmq::buffer(parts[i]),
                   i + 1 < std::size(parts) ? zmq::send_flags::sndmore : zmq::send_flags::none);
    }
  }
}

}  // namespace ribo
