// WorkerService: the master's side of its workers, the same for a sweep and for a rescore. The
// keys and the endpoint are checked before anything is written; then the dispatcher listens,
// and local workers start once the caller has recorded where it listens.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>
#include <zmq.hpp>

#include "common/util/result.h"
#include "master/cluster/dispatcher.h"
#include "master/cluster/local_workers.h"
#include "master/sweep/run_sweep.h"

namespace ribo {

// The keys and the endpoint asked for, checked (resolved, allowed, bindable).
struct Listening {
  std::optional<DispatcherConfig::Curve> curve;
  std::string asked_bind;  // Resolved; empty when none was asked for.
};
Result<Listening> CheckListening(const SweepRunOptions& options);

// Local workers asked for; by default one per core without --bind and none with it.
int LocalWorkerCount(const SweepRunOptions& options);

// The endpoint to listen on: the one asked for, else `previous` (the endpoint a resumed sweep
// used before, so that workers started elsewhere find it again; empty for none), else any free
// port on loopback. Refused where the endpoint policy refuses it.
Result<std::string> ChooseEndpoint(const SweepRunOptions& options, const Listening& listening,
                                   const std::string& previous);

class WorkerService {
 public:
  // Listens on `bind` for the jobs of `sweep_id` and `epoch`. Under CURVE, local workers get a
  // key pair of their own, written under `state_dir` and added to the allow-list.
  static Result<std::unique_ptr<WorkerService>> Listen(const SweepRunOptions& options,
                                                       Listening listening, const std::string& bind,
                                                       const std::string& sweep_id,
                                                       std::uint64_t epoch,
                                                       const std::string& state_dir);

  // Starts the local workers asked for, logging to `log_dir`.
  Status StartLocalWorkers(const std::string& log_dir);

  Dispatcher& dispatcher() { return *dispatcher_; }
  const std::string& endpoint() const { return dispatcher_->endpoint(); }
  // Restarts local workers that exited.
  void Reap();
  // Goodbyes to the workers, a moment for them to leave, and local workers time to exit.
  void SayGoodbye(JobSource& source);

 private:
  explicit WorkerService(const SweepRunOptions& options) : options_(options) {}

  const SweepRunOptions& options_;
  zmq::context_t context_{1};
  std::optional<Dispatcher> dispatcher_;
  std::vector<std::string> local_worker_args_;
  std::optional<LocalWorkers> workers_;
};

}  // namespace ribo
