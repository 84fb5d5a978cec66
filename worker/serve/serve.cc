// The worker's connection state machine: connecting, awaiting welcome, serving.
#include "worker/serve/serve.h"

#include <spdlog/spdlog.h>
#include <unistd.h>
#include <zmq.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <optional>
#include <thread>
#include <zmq.hpp>

#include "common/net/envelope.h"
#include "common/util/log_limiter.h"
#include "worker/serve/evaluator_thread.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;
using Clock = std::chrono::steady_clock;

std::chrono::duration<double> Seconds(double s) { return std::chrono::duration<double>(s); }

std::string HostName() {
  char name[256] = {};
  if (gethostname(name, sizeof(name) - 1) != 0) return "unknown";
  return name;
}

class Connection {
 public:
  Connection(zmq::context_t& context, const ServeOptions& options)
      : options_(options),
        socket_(context, zmq::socket_type::dealer),
        heartbeat_(Seconds(options.heartbeat_interval_s)) {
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
    pb::Envelope hello;
    hello.mutable_hello()->set_credit(options.credit);
    hello.mutable_hello()->set_host(HostName());
    hello.mutable_hello()->set_pid(static_cast<std::uint32_t>(getpid()));
    Send(std::move(hello));
    last_heard_ = Clock::now();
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
  bool welcomed() const { return welcomed_; }
  void Welcome(const pb::Welcome& welcome) {
    welcomed_ = true;
    if (welcome.heartbeat_interval_s() > 0) heartbeat_ = Seconds(welcome.heartbeat_interval_s());
  }
  void Heard() { last_heard_ = Clock::now(); }
  bool MasterLost() const {
    // Before the Welcome, a master that does not answer within the same grace is just as lost.
    return Clock::now() - last_heard_ > heartbeat_ * static_cast<double>(options_.missed_beats);
  }
  std::chrono::duration<double> heartbeat() const { return heartbeat_; }

  void Send(pb::Envelope envelope) { SendBytes(EncodeEnvelope(std::move(envelope))); }
  void SendBytes(const std::string& bytes) {
    (void)socket_.send(zmq::buffer(bytes), zmq::send_flags::dontwait);
    last_sent_ = Clock::now();
  }
  void BeatIfQuiet() {
    if (welcomed_ && Clock::now() - last_sent_ >= heartbeat_) {
      pb::Envelope beat;
      beat.mutable_heartbeat();
      Send(std::move(beat));
    }
  }

 private:
  const ServeOptions& options_;
  zmq::socket_t socket_;
  zmq::socket_t monitor_;  // Of failed handshakes (CURVE only); no handle without.
  std::chrono::duration<double> heartbeat_;
  bool welcomed_ = false;
  Clock::time_point last_heard_;
  Clock::time_point last_sent_ = Clock::now();
};

// Sleeps for `seconds`, waking early when asked to stop.
void SleepUnlessStopped(double seconds, const std::atomic<bool>& stop) {
  const auto until = Clock::now() + Seconds(seconds);
  while (!stop && Clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

}  // namespace

int Serve(const ServeOptions& options, const std::atomic<bool>& stop) {
  zmq::context_t context(1);
  EvaluatorThread evaluator(context, std::max<std::uint32_t>(options.credit, 1));
  double backoff = options.min_backoff_s;
  std::uint64_t malformed = 0;
  // What a master (or something posing as one) can make this worker log is rate-limited.
  LogLimiter limiter(10, 30, std::chrono::seconds(60));
  std::uint64_t left_out = 0;
  const auto may_log = [&] { return limiter.Allow("master", Clock::now(), &left_out); };
  const auto left_out_note = [&] {
    return left_out ? " (" + std::to_string(left_out) + " lines like it left out)" : std::string();
  };
  std::uint64_t failed_handshakes = 0;
  spdlog::info("worker {} pid {}: connecting to {}{}", HostName(), getpid(), options.endpoint,
               options.curve ? " with CURVE key " + options.curve->own.public_key : "");

  while (!stop) {
    std::optional<Connection> connection;
    connection.emplace(context, options);
    bool reconnect = false;
    while (!stop && !reconnect) {
      zmq::pollitem_t items[] = {{connection->socket().handle(), 0, ZMQ_POLLIN, 0},
                                 {evaluator.results().handle(), 0, ZMQ_POLLIN, 0},
                                 {connection->monitor_handle(), 0, ZMQ_POLLIN, 0}};
      try {
        zmq::poll(items, connection->monitor_handle() ? 3 : 2, std::chrono::milliseconds(100));
      } catch (const zmq::error_t& e) {
        if (e.num() != EINTR) throw;
        continue;  // A signal: `stop` says whether to go on.
      }

      // A handshake the master refused: said once clearly, then counted (libzmq retries).
      if (items[2].revents & ZMQ_POLLIN) {
        while (auto event = connection->ReadMonitorEvent()) {
          if (++failed_handshakes > 1) continue;
          if (event->first == ZMQ_EVENT_HANDSHAKE_FAILED_AUTH) {
            spdlog::error(
                "the master refused this worker's key (ZAP status {}): add its public key {} to "
                "the master's --authorized-keys; retrying",
                event->second, options.curve->own.public_key);
          } else {
            spdlog::error(
                "the CURVE handshake with the master failed (error {:#x}): is --master-key the "
                "master's public key? retrying",
                event->second);
          }
        }
      }

      // Results of finished jobs go to the master (of a welcomed connection only).
      if (items[1].revents & ZMQ_POLLIN) {
        zmq::message_t message;
        if (evaluator.results().recv(message, zmq::recv_flags::dontwait) &&
            connection->welcomed()) {
          connection->SendBytes(message.to_string());
        }
      }

      while (items[0].revents & ZMQ_POLLIN) {
        zmq::message_t message;
        if (!connection->socket().recv(message, zmq::recv_flags::dontwait)) break;
        connection->Heard();
        Result<pb::Envelope> envelope = DecodeEnvelope(message.to_string_view());
        if (!envelope) {
          ++malformed;
          if (may_log()) {
            spdlog::warn("dropped a message from the master: {} ({} so far){}", envelope.error(),
                         malformed, left_out_note());
          }
          continue;
        }
        if (envelope->protocol_version() != kProtocolVersion) {
          spdlog::error("the master speaks protocol version {}, this worker {}; exiting",
                        envelope->protocol_version(), kProtocolVersion);
          return kServeRefused;
        }
        switch (envelope->body_case()) {
          case pb::Envelope::kWelcome:
            connection->Welcome(envelope->welcome());
            backoff = options.min_backoff_s;
            spdlog::info("serving sweep {} (master epoch {})",
                         Printable(envelope->welcome().sweep_id()), envelope->welcome().epoch());
            break;
          case pb::Envelope::kRefusal:
            spdlog::error("refused by the master: {}",
                          Printable(envelope->refusal().reason(), 200));
            return kServeRefused;
          case pb::Envelope::kJob:
            if (connection->welcomed() && !evaluator.Push(std::move(*envelope->mutable_job())) &&
                may_log()) {
              spdlog::warn("dropped a job beyond this worker's credit of {}{}", options.credit,
                           left_out_note());
            }
            break;
          case pb::Envelope::kFault:
            if (may_log()) {
              const pb::Fault& fault = envelope->fault();
              spdlog::warn(
                  "the master refused this worker's result of run {} generation {} individual "
                  "{}: {}{}",
                  fault.key().run(), fault.key().generation(), fault.key().individual(),
                  Printable(fault.reason(), 200), left_out_note());
            }
            break;
          case pb::Envelope::kReset:
            spdlog::info("the master does not know this worker (it restarted); saying hello again");
            evaluator.ClearQueue();
            reconnect = true;
            backoff = 0;
            break;
          case pb::Envelope::kGoodbye:
            evaluator.ClearQueue();
            if (options.exit_on_goodbye) {
              spdlog::info("the sweep is over; exiting");
              return kServeStopped;
            }
            spdlog::info("the master said goodbye; waiting for the next one");
            reconnect = true;
            break;
          default:  // Heartbeats only prove the master alive; others are not for workers.
            break;
        }
        if (reconnect) break;
      }
      if (reconnect) break;

      if (connection->MasterLost()) {
        spdlog::warn("no word from the master for {:.1f} s; reconnecting{}",
                     (connection->heartbeat() * static_cast<double>(options.missed_beats)).count(),
                     connection->welcomed() ? ""
                     : options.curve
                         ? " (with keys, check --master-key and that this worker's key is listed "
                           "in the master's --authorized-keys)"
                         : " (a master with keys needs --curve-secret and --master-key)");
        const std::size_t dropped = evaluator.ClearQueue();
        if (dropped > 0) spdlog::info("dropped {} queued jobs of the lost master", dropped);
        reconnect = true;
        break;
      }
      connection->BeatIfQuiet();
    }
    connection.reset();
    if (stop) break;
    SleepUnlessStopped(backoff, stop);
    backoff = std::clamp(backoff * 2, options.min_backoff_s, options.max_backoff_s);
  }
  return kServeStopped;
}

}  // namespace ribo
