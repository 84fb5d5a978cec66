// civetweb's server with a handler a path; the answers are built here and written whole.
#include "common/ops/status_server.h"

#include <CivetServer.h>
#include <prometheus/registry.h>
#include <prometheus/text_serializer.h>

#include <functional>
#include <utility>
#include <vector>

namespace ribo {
namespace {

using Clock = std::chrono::steady_clock;

void Answer(mg_connection* connection, int status, const std::string& content_type,
            const std::string& body) {
  const char* reason = status == 200 ? "OK" : (status == 503 ? "Service Unavailable" : "Error");
  mg_printf(connection,
            "HTTP/1.1 %d %s\r\nContent-Type: %s\r\nContent-Length: %zu\r\nCache-Control: "
            "no-store\r\nConnection: close\r\n\r\n",
            status, reason, content_type.c_str(), body.size());
  mg_write(connection, body.data(), body.size());
}

}  // namespace

HealthAnswer Health(Clock::time_point last_turn, Clock::time_point now,
                    Clock::duration stale_after) {
  const auto since = std::chrono::duration_cast<std::chrono::milliseconds>(now - last_turn);
  if (now - last_turn <= stale_after) return {200, "ok\n"};
  return {503, "the main loop has not turned for " + std::to_string(since.count() / 1000) +
                   " s (the limit is " +
                   std::to_string(
                       std::chrono::duration_cast<std::chrono::seconds>(stale_after).count()) +
                   " s)\n"};
}

// One handler a path, each answering from the server's state.
class StatusServer::Handlers {
 public:
  struct Answered {
    int status;
    std::string content_type;
    std::string body;
  };
  class Route : public CivetHandler {
   public:
    explicit Route(std::function<Answered()> answer) : answer_(std::move(answer)) {}
    bool handleGet(CivetServer* /*server*/, mg_connection* connection) override {
      const Answered a = answer_();
      Answer(connection, a.status, a.content_type, a.body);
      return true;
    }

   private:
    std::function<Answered()> answer_;
  };

  Handlers(const StatusServer& server, const std::string& address,
           const std::vector<StatusPage>& pages)
      : metrics([&server] {
          return Answered{200, "text/plain; version=0.0.4; charset=utf-8",
                          prometheus::TextSerializer().Serialize(server.registry_->Collect())};
        }),
        healthz([&server] {
          const Clock::time_point last{Clock::duration(server.last_turn_.load())};
          HealthAnswer h = Health(last, Clock::now(), server.stale_after_);
          return Answered{h.status, "text/plain; charset=utf-8", std::move(h.body)};
        }),
        readyz([&server] {
          const bool ready = server.ready_;
          return Answered{ready ? 200 : 503, "text/plain; charset=utf-8",
                          ready ? "ready\n" : "not ready: the sweep is loading\n"};
        }),
        civet(std::vector<std::string>{"listening_ports", address, "num_threads", "2",
                                       "enable_keep_alive", "no"}) {
    // civetweb matches a handler's path as a prefix; "$" makes it the whole path.
    civet.addHandler("/metrics$", metrics);
    civet.addHandler("/healthz$", healthz);
    civet.addHandler("/readyz$", readyz);
    for (const StatusPage& page : pages) {
      more.push_back(std::make_unique<Route>([page] {
        return Answered{200, page.content_type, page.body()};
      }));
      civet.addHandler(page.path + "$", *more.back());
    }
  }

  Route metrics;
  Route healthz;
  Route readyz;
  std::vector<std::unique_ptr<Route>> more;
  CivetServer civet;  // Last: it stops, joining its threads, before the handlers go.
};

Result<std::unique_ptr<StatusServer>> StatusServer::Start(
    const std::string& address, std::shared_ptr<prometheus::Registry> registry,
    Clock::duration stale_after, const std::vector<StatusPage>& pages) {
  const auto colon = address.rfind(':');
  if (colon == std::string::npos || colon + 1 == address.size())
    return Error{"--metrics-bind " + address + ": give HOST:PORT (127.0.0.1:9464; port 0: any)"};
  std::unique_ptr<StatusServer> server(new StatusServer());
  server->registry_ = std::move(registry);
  server->stale_after_ = stale_after;
  server->Turned();
  try {
    server->handlers_ = std::make_unique<Handlers>(*server, address, pages);
  } catch (const CivetException& e) {
    return Failure("--metrics-bind " + address + ": cannot listen: " + e.what());
  }
  const std::vector<int> ports = server->handlers_->civet.getListeningPorts();
  if (ports.empty()) return Failure("--metrics-bind " + address + ": not listening");
  server->url_ = "http://" + address.substr(0, colon) + ":" + std::to_string(ports.front());
  return server;
}

StatusServer::~StatusServer() = default;

void StatusServer::Turned() { last_turn_ = Clock::now().time_since_epoch().count(); }

}  // namespace ribo
