// The worker's socket loop: the connection, the evaluator and the clock around WorkerSession.
#include "worker/serve/serve.h"

#include <spdlog/spdlog.h>
#include <unistd.h>
#include <zmq.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <functional>
#include <optional>
#include <thread>
#include <zmq.hpp>

#include "common/cli/write_log.h"
#include "common/net/envelope.h"
#include "common/util/seconds.h"
#include "worker/serve/evaluator_thread.h"
#include "worker/serve/session.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using Clock = std::chrono::steady_clock;

std::string HostName() {
  char name[256] = {};
  if (gethostname(name, sizeof(name) - 1) != 0) return "unknown";
  return name;
}

// One connection to the master: the DEALER socket and, under CURVE, the monitor of failed
// handshakes.
class Connection {
 public:
  Connection(zmq::context_t& context, const ServeOptions& options)
      : socket_(context, zmq::socket_type::dealer) {
    socket_.set(zmq::sockopt::linger, 0);
    // libzmq drops the connection of a peer that sends more (a master never does).
    socket_.set(zmq::sockopt::maxmsgsize, static_cast<std::int64_t>(kMaxMessageBytes));
    if (options.curve) {
      socket_.set(zmq::sockopt::curve_serverkey, options.curve->master_key);
      socket_.set(zmq::sockopt::curve_publickey, options.curve->own.public_key);
      socket_.set(zmq::sockopt::curve_secretkey, options.curve->own.secret_key);
      // Failed handshakes are only visible as monitor events.
      static std::atomic<int> monitors{0};
      const std::string monitor = "inproc://ribo-worker-monitor-" + std::to_string(monitors++);
      if (zmq_socket_monitor(socket_.handle(), monitor.c_str(),
                             ZMQ_EVENT_HANDSHAKE_FAILED_AUTH | ZMQ_EVENT_HANDSHAKE_FAILED_PROTOCOL |
                                 ZMQ_EVENT_HANDSHAKE_FAILED_NO_DETAIL) == 0) {
        monitor_ = zmq::socket_t(context, zmq::socket_type::pair);
        monitor_.set(zmq::sockopt::linger, 0);
        monitor_.connect(monitor);
      }
    }
    socket_.connect(options.endpoint);
  }

  zmq::socket_t& socket() { return socket_; }
  // The monitor of failed handshakes (CURVE only), or nullptr.
  void* monitor_handle() { return monitor_.handle(); }
  // The next failed handshake reported: event and value (the ZAP status for an auth failure).
  std::optional<std::pair<std::uint16_t, std::uint32_t>> ReadMonitorEvent() {
    zmq::message_t event;
    zmq::message_t address;
    if (monitor_.handle() == nullptr || !monitor_.recv(event, zmq::recv_flags::dontwait)) {
      return std::nullopt;
    }
    if (event.more()) (void)monitor_.recv(address, zmq::recv_flags::dontwait);
    if (event.size() < 6) return std::nullopt;
    std::uint16_t id = 0;
    std::uint32_t value = 0;
    std::memcpy(&id, event.data(), sizeof(id));
    std::memcpy(&value, static_cast<const char*>(event.data()) + sizeof(id), sizeof(value));
    return std::make_pair(id, value);
  }

 private:
  zmq::socket_t socket_;
  zmq::socket_t monitor_;  // Of failed handshakes (CURVE only); no handle without.
};

// Does what the session said, but reconnecting and exiting, which the loop reads from
// `actions`.
void Apply(const SessionActions& actions, WorkerSession& session, Connection& connection,
           EvaluatorThread& evaluator, ServeProgress& progress) {
  progress.jobs_received += actions.evaluate.size();
  WriteLog(actions.log);
  if (actions.clear_queue) {
    if (const std::size_t dropped = evaluator.ClearQueue(); dropped > 0) {
      spdlog::info("dropped {} queued jobs", dropped);
    }
  }
  for (const std::string& bytes : actions.send) {
    (void)connection.socket().send(zmq::buffer(bytes), zmq::send_flags::dontwait);
  }
  for (const pb::EvaluationJob& job : actions.evaluate) {
    if (!evaluator.Push(job))
      Apply(session.JobDropped(Clock::now()), session, connection, evaluator, progress);
  }
}

// Sleeps for `seconds`, waking early when asked to stop; waiting is the loop's work then, so
// it still counts as turning.
void SleepUnlessStopped(double seconds, const std::atomic<bool>& stop,
                        const std::function<void()>& turned) {
  const auto until = Clock::now() + Seconds(seconds);
  while (!stop && Clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    turned();
  }
}

}  // namespace

int Serve(const ServeOptions& options, const std::atomic<bool>& stop) {
  zmq::context_t context(1);
  EvaluatorThread evaluator(context, std::max<std::uint32_t>(options.session.credit, 1),
                            options.straggler);
  SessionConfig config = options.session;
  config.curve = options.curve.has_value();
  if (options.curve) config.curve_public_key = options.curve->own.public_key;
  config.host = HostName();
  config.pid = static_cast<std::uint32_t>(getpid());
  WorkerSession session(config);
  spdlog::info("worker {} pid {}: connecting to {}{}", config.host, config.pid, options.endpoint,
               options.curve ? " with CURVE key " + options.curve->own.public_key : "");

  ServeProgress progress;
  const auto turned = [&] {
    progress.welcomed = session.welcomed();
    if (options.on_turn) options.on_turn(progress);
  };
  while (!stop) {
    Connection connection(context, options);
    ++progress.connections;
    SessionActions actions = session.Connect(Clock::now());
    Apply(actions, session, connection, evaluator, progress);
    while (!stop && !actions.reconnect && !actions.exit) {
      zmq::pollitem_t items[] = {{connection.socket().handle(), 0, ZMQ_POLLIN, 0},
                                 {evaluator.results().handle(), 0, ZMQ_POLLIN, 0},
                                 {connection.monitor_handle(), 0, ZMQ_POLLIN, 0}};
      try {
        zmq::poll(items, connection.monitor_handle() ? 3 : 2, std::chrono::milliseconds(100));
      } catch (const zmq::error_t& e) {
        if (e.num() != EINTR) throw;
        continue;  // A signal: `stop` says whether to go on.
      }
      if (items[2].revents & ZMQ_POLLIN) {
        while (auto event = connection.ReadMonitorEvent()) {
          SessionActions failed = session.HandshakeFailed(
              event->first == ZMQ_EVENT_HANDSHAKE_FAILED_AUTH, event->second);
          const std::optional<int> refused = failed.exit;  // A refused key ends the worker.
          Apply(failed, session, connection, evaluator, progress);
          if (refused) actions.exit = refused;
        }
        if (actions.exit) break;
      }
      if (items[1].revents & ZMQ_POLLIN) {
        zmq::message_t message;
        if (evaluator.results().recv(message, zmq::recv_flags::dontwait)) {
          const SessionActions forwarded = session.Forward(message.to_string(), Clock::now());
          progress.results_sent += forwarded.send.size();
          Apply(forwarded, session, connection, evaluator, progress);
        }
      }
      while (items[0].revents & ZMQ_POLLIN && !actions.reconnect && !actions.exit) {
        zmq::message_t message;
        if (!connection.socket().recv(message, zmq::recv_flags::dontwait)) break;
        actions = session.Receive(message.to_string_view(), Clock::now());
        Apply(actions, session, connection, evaluator, progress);
      }
      if (actions.reconnect || actions.exit) break;
      actions = session.Tick(Clock::now());
      Apply(actions, session, connection, evaluator, progress);
      turned();
    }
    turned();
    if (actions.exit) return *actions.exit;
    if (stop) break;
    SleepUnlessStopped(session.NextBackoff(), stop, turned);
  }
  return kServeStopped;
}

}  // namespace ribo
