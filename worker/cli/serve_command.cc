#include "worker/cli/serve_command.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <memory>

#include "common/cli/exit_status.h"
#include "common/net/endpoint_policy.h"
#include "common/ops/status_server.h"
#include "worker/serve/worker_metrics.h"

namespace ribo {
namespace {

int Fail(const Error& error) { return ReportError("ribo-worker", error); }

}  // namespace

ServeCommand::ServeCommand(CLI::App& app) {
  app.add_option("--connect", serve_.endpoint, "Serve the master at ENDPOINT (tcp://HOST:PORT)")
      ->type_name("ENDPOINT");
  app.add_option("--credit", serve_.session.credit,
                 "Jobs held at once: one running, the rest queued")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  app.add_flag("--wait-for-next-sweep", wait_for_next_sweep_,
               "When the master ends its sweep, wait for the next master at the same endpoint "
               "instead of exiting 0 (a pool of workers on a machine)");
  app.add_flag("--exit-with-master", exit_with_master_,
               "Exit 0 when the master ends its sweep: the default, kept for scripts")
      ->excludes("--wait-for-next-sweep");
  app.add_option("--log-level", log_level_, "trace, debug, info, warn, error")
      ->capture_default_str();
  app.add_option("--test-slowdown", serve_.straggler.slowdown,
                 "Testing only: send each result after F times its evaluation's time")
      ->type_name("F")
      ->check(CLI::Range(1.0, 1000.0))
      ->group("Testing");
  app.add_flag("--test-stall", serve_.straggler.stall,
               "Testing only: take jobs and never answer them (heartbeats go on)")
      ->group("Testing");
  app.add_option("--curve-secret", curve_secret_,
                 "This worker's CURVE secret key (ribo-master keygen); needs --master-key")
      ->type_name("FILE");
  app.add_option("--master-key", master_key_,
                 "The master's CURVE public key (its .pub file): talk only to that master")
      ->type_name("FILE");
  app.add_option("--metrics-bind", metrics_bind_,
                 "Serve Prometheus metrics (/metrics), /healthz and /readyz over HTTP at "
                 "HOST:PORT (port 0: any); loopback only without CURVE keys")
      ->type_name("HOST:PORT");
  app.add_option("--health-stale-s", health_stale_s_,
                 "/healthz fails once the worker's loop has not turned for this long")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 86400.0));
}

int ServeCommand::Run(const std::atomic<bool>& stop) const {
  if (serve_.endpoint.empty()) {
    return Fail(
        Error{"give --connect ENDPOINT, or a command (eval, fold, replay, export); see "
              "--help"});
  }
  if (curve_secret_.empty() != master_key_.empty()) {
    return Fail(Error{"--curve-secret and --master-key go together"});
  }
  ServeOptions serve = serve_;
  serve.session.exit_on_goodbye = !wait_for_next_sweep_;
  if (!curve_secret_.empty()) {
    if (!CurveAvailable()) return Fail(Error{"this libzmq was built without CURVE"});
    Result<CurveKeyPair> own = ReadSecretKeyFile(curve_secret_);
    if (!own) return Fail(own.failure().Within("--curve-secret "));
    Result<std::string> master = ReadPublicKeyFile(master_key_);
    if (!master) return Fail(master.failure().Within("--master-key "));
    serve.curve = ServeOptions::Curve{std::move(own).value(), std::move(master).value()};
  }
  spdlog::set_level(spdlog::level::from_str(log_level_));
  spdlog::set_pattern("%Y-%m-%d %H:%M:%S.%e [worker %P] %l: %v");
  // Metrics: /readyz is 200 while a master has welcomed this worker.
  WorkerMetrics metrics;
  std::unique_ptr<StatusServer> server;
  if (!metrics_bind_.empty()) {
    if (!serve.curve && !IsLoopbackEndpoint("tcp://" + metrics_bind_)) {
      return Fail(Error{"--metrics-bind " + metrics_bind_ +
                        ": without CURVE keys (--curve-secret, --master-key) only a loopback "
                        "address may serve metrics, such as 127.0.0.1:9465"});
    }
    const auto stale = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(health_stale_s_));
    Result<std::unique_ptr<StatusServer>> started =
        StatusServer::Start(metrics_bind_, metrics.registry(), stale);
    if (!started) return Fail(started.failure());
    server = std::move(started).value();
    spdlog::info("metrics on {}/metrics, health on /healthz and /readyz", server->url());
    serve.on_turn = [&metrics, &server](const ServeProgress& progress) {
      metrics.Update(progress);
      server->SetReady(progress.welcomed);
      server->Turned();
    };
  }
  return Serve(serve, stop);
}

}  // namespace ribo
