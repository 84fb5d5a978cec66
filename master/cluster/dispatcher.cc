// The master's socket loop: the ROUTER, the ZAP handler and the clock around DispatcherCore.
#include "master/cluster/dispatcher.h"

#include <algorithm>
#include <cerrno>
#include <iterator>
#include <set>
#include <utility>
#include <vector>

#include "common/cli/write_log.h"
#include "common/net/envelope.h"

namespace ribo {

Dispatcher::Dispatcher(zmq::context_t& context, const std::string& endpoint,
                       DispatcherConfig config)
    : socket_(context, zmq::socket_type::router), core_(config) {
  if (config.curve) {
    // The handler first: a socket that binds before it exists admits everyone.
    zap_.emplace(context, config.curve->authorized);
    socket_.set(zmq::sockopt::curve_server, 1);
    socket_.set(zmq::sockopt::curve_secretkey, config.curve->server.secret_key);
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
  if (zap_ && (items[1].revents & ZMQ_POLLIN)) zap_->HandlePending();
  if (items[0].revents & ZMQ_POLLIN) Receive(source);
  Apply(core_.Tick(Clock::now(), source), source);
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
      Apply(core_.Misframed(frames[0].to_string_view(), frames.size(), Clock::now()), source);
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
    Apply(core_.Receive(frames[0].to_string_view(), frames[1].to_string_view(), key_name,
                        Clock::now(), source),
          source);
  }
}

void Dispatcher::Apply(DispatcherActions actions, JobSource& source) {
  WriteLog(actions.log);
  std::set<std::string> lost;  // In this batch: their later messages in it are not sent.
  for (std::size_t i = 0; i < actions.send.size(); ++i) {
    const PeerMessage& message = actions.send[i];
    if (lost.contains(message.peer) || SendBytes(message.peer, message.bytes) ||
        !message.lost_if_unsent) {
      continue;
    }
    lost.insert(message.peer);
    DispatcherActions after =
        core_.Unreachable(message.peer, message.lost_if_unsent, Clock::now(), source);
    WriteLog(after.log);
    // The jobs it held go to other workers after the rest of this batch.
    std::move(after.send.begin(), after.send.end(), std::back_inserter(actions.send));
  }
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
  return true;
}

DispatcherCounters Dispatcher::counters() const {
  DispatcherCounters counters = core_.counters();
  if (zap_) counters.keys_refused = zap_->counters().refused;
  return counters;
}

void Dispatcher::SayGoodbye() {
  for (const PeerMessage& message : core_.Goodbye(Clock::now()).send) {
    (void)SendBytes(message.peer, message.bytes);
  }
}

}  // namespace ribo
