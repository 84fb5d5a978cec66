// StatusServer: the HTTP side of a long-running program, for the people and systems that watch
// it. It serves a Prometheus registry at /metrics (the text exposition format), /healthz (200
// while the program's main loop keeps turning, 503 once it has not turned for `stale_after`:
// a hung master fails its liveness probe), /readyz (200 once the program says it is ready:
// the sweep loaded and listening) and any pages the program adds. civetweb serves, on threads of
// its own; the registry's metrics, the two flags below and the pages' bodies are safe to set
// from the main loop meanwhile.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "common/util/result.h"

namespace prometheus {
class Registry;
}  // namespace prometheus

namespace ribo {

// What /healthz answers, from when the loop last turned: a pure rule, tested alone.
struct HealthAnswer {
  int status = 200;
  std::string body;
};
HealthAnswer Health(std::chrono::steady_clock::time_point last_turn,
                    std::chrono::steady_clock::time_point now,
                    std::chrono::steady_clock::duration stale_after);

// A page more, at `path` ("/dashboard", that path alone): its body is asked for at each
// request, on a server thread.
struct StatusPage {
  std::string path;
  std::string content_type;
  std::function<std::string()> body;
};

class StatusServer {
 public:
  // Listens on `address` ("127.0.0.1:9464", "[::1]:0", "0.0.0.0:9464"; port 0 picks a free one).
  // Fails, saying why, when it cannot listen there. The caller decides who may bind where.
  static Result<std::unique_ptr<StatusServer>> Start(
      const std::string& address, std::shared_ptr<prometheus::Registry> registry,
      std::chrono::steady_clock::duration stale_after, const std::vector<StatusPage>& pages = {});
  ~StatusServer();
  StatusServer(const StatusServer&) = delete;
  StatusServer& operator=(const StatusServer&) = delete;

  // "http://127.0.0.1:PORT", with the port it listens on.
  const std::string& url() const { return url_; }

  // The main loop turned: /healthz is fresh for another `stale_after`.
  void Turned();
  // Whether /readyz answers 200.
  void SetReady(bool ready) { ready_ = ready; }

 private:
  class Handlers;
  StatusServer() = default;

  std::shared_ptr<prometheus::Registry> registry_;
  std::chrono::steady_clock::duration stale_after_{};
  std::atomic<std::chrono::steady_clock::rep> last_turn_{0};
  std::atomic<bool> ready_{false};
  std::string url_;
  std::unique_ptr<Handlers> handlers_;
};

}  // namespace ribo
