// The master's side of its workers: keys, endpoint, dispatcher, local workers.
#include "master/sweep/worker_service.h"

#include <spdlog/spdlog.h>

#include <thread>

#include "common/net/curve_keys.h"
#include "common/net/endpoint_policy.h"
#include "master/sweep/sweep_dir.h"

namespace ribo {
namespace {

// The master's keys and the allow-list, read from the files given; unset without keys.
Result<std::optional<DispatcherConfig::Curve>> LoadCurve(const SweepRunOptions& options) {
  if (options.curve_secret_file.empty() && options.authorized_keys.empty()) {
    return std::optional<DispatcherConfig::Curve>();
  }
  if (options.curve_secret_file.empty() || options.authorized_keys.empty()) {
    return Error{"--curve-secret and --authorized-keys go together"};
  }
  if (!CurveAvailable()) return Error{"this libzmq was built without CURVE"};
  Result<CurveKeyPair> server = ReadSecretKeyFile(options.curve_secret_file);
  if (!server) return server.failure().Within("--curve-secret ");
  Result<AllowList> authorized = ReadAuthorizedKeys(options.authorized_keys);
  if (!authorized) return authorized.failure().Within("--authorized-keys ");
  return std::optional<DispatcherConfig::Curve>(
      DispatcherConfig::Curve{std::move(server).value(), std::move(authorized).value()});
}

// Local workers under CURVE get a key pair made for this master alone, added to its allow-list
// and written under state/ (secret mode 0600); the arguments that give them their keys.
Result<std::vector<std::string>> LocalWorkerKeys(const std::string& state_dir,
                                                 DispatcherConfig::Curve& curve) {
  Result<CurveKeyPair> pair = GenerateCurveKeyPair();
  if (!pair) return Failure(pair.error());
  const std::string prefix = state_dir + "/local-worker";
  if (Status written = WriteKeyPair(prefix, *pair, /*overwrite=*/true); !written) {
    return written.failure();
  }
  const std::string master_key = state_dir + "/master.pub";
  if (Status written = WriteFileAtomically(master_key, curve.server.public_key + " master\n");
      !written) {
    return written.failure();
  }
  curve.authorized.Add(AuthorizedKey{pair->public_key, "local workers", prefix + ".pub"});
  return std::vector<std::string>{"--curve-secret", prefix + ".key", "--master-key", master_key};
}

}  // namespace

Result<Listening> CheckListening(const SweepRunOptions& options) {
  Result<std::optional<DispatcherConfig::Curve>> curve = LoadCurve(options);
  if (!curve) return curve.failure();
  Listening listening{std::move(curve).value(), {}};
  if (options.bind.empty()) return listening;
  Result<std::string> resolved = ResolveBindEndpoint(options.bind);
  if (!resolved) return resolved.failure().Within("cannot listen on ");
  listening.asked_bind = *resolved;
  if (std::string refusal =
          BindRefusal(listening.asked_bind, listening.curve.has_value(), options.insecure_bind);
      !refusal.empty()) {
    return Error{std::move(refusal)};
  }
  try {
    zmq::context_t probe_context(1);
    zmq::socket_t probe(probe_context, zmq::socket_type::router);
    probe.set(zmq::sockopt::linger, 0);
    probe.bind(listening.asked_bind);
  } catch (const zmq::error_t& e) {
    return Error{"cannot listen on " + options.bind + ": " + e.what()};
  }
  return listening;
}

int LocalWorkerCount(const SweepRunOptions& options) {
  if (options.local_workers >= 0) return options.local_workers;
  if (!options.bind.empty()) return 0;
  return static_cast<int>(std::max(1U, std::thread::hardware_concurrency()));
}

Result<std::string> ChooseEndpoint(const SweepRunOptions& options, const Listening& listening,
                                   const std::string& previous) {
  std::string bind = listening.asked_bind;
  if (bind.empty()) bind = previous;
  if (bind.empty()) bind = "tcp://127.0.0.1:*";
  if (const std::string refusal =
          BindRefusal(bind, listening.curve.has_value(), options.insecure_bind);
      !refusal.empty()) {
    return Error{refusal + " (the endpoint of the previous master; --bind picks another)"};
  }
  if (!listening.curve.has_value() && !IsLoopbackEndpoint(bind)) {
    spdlog::warn(
        "listening on {} without keys (--insecure-bind): any machine that reaches it can join "
        "the sweep and send it results",
        bind);
  }
  return bind;
}

Result<std::unique_ptr<WorkerService>> WorkerService::Listen(
    const SweepRunOptions& options, Listening listening, const std::string& bind,
    const std::string& sweep_id, std::uint64_t epoch, const std::string& state_dir) {
  std::unique_ptr<WorkerService> service(new WorkerService(options));
  if (listening.curve.has_value() && LocalWorkerCount(options) > 0) {
    Result<std::vector<std::string>> args = LocalWorkerKeys(state_dir, *listening.curve);
    if (!args) return args.failure();
    service->local_worker_args_ = std::move(args).value();
  }
  DispatcherConfig config;
  config.sweep_id = sweep_id;
  config.epoch = epoch;
  config.heartbeat_interval_s = options.heartbeat_interval_s;
  config.job_deadline_s = options.job_deadline_s;
  config.backup_after = options.backup_after;
  if (listening.curve.has_value()) {
    spdlog::info("CURVE on: master public key {}, {} authorized worker keys",
                 listening.curve->server.public_key, listening.curve->authorized.size());
  }
  config.curve = std::move(listening.curve);
  try {
    service->dispatcher_.emplace(service->context_, bind, config);
  } catch (const zmq::error_t& e) {
    return Error{"cannot listen on " + bind + ": " + e.what()};
  }
  return service;
}

Status WorkerService::StartLocalWorkers(const std::string& log_dir) {
  const int local = LocalWorkerCount(options_);
  Result<LocalWorkers> workers = LocalWorkers::Start(
      local, options_.worker_binary.empty() ? DefaultWorkerBinary() : options_.worker_binary,
      dispatcher_->endpoint(), log_dir, local_worker_args_);
  if (!workers) return workers.failure();
  workers_.emplace(std::move(workers).value());
  if (local > 0) spdlog::info("started {} local workers", local);
  return Status::Ok();
}

void WorkerService::Reap() {
  if (workers_) workers_->Reap();
}

void WorkerService::SayGoodbye(JobSource& source) {
  dispatcher_->SayGoodbye();
  for (int i = 0; i < 5; ++i) dispatcher_->Poll(std::chrono::milliseconds(20), source);
  if (workers_) workers_->Wait(2.0);
}

}  // namespace ribo
