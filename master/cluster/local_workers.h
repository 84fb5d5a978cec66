// LocalWorkers: worker processes a master starts on its own machine. They die with the master
// (PR_SET_PDEATHSIG), are restarted when they exit early, and log to files.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

#include "common/util/result.h"

namespace ribo {

class LocalWorkers {
 public:
  // Starts `count` copies of `binary --connect endpoint --exit-with-master extra_args...`, each
  // logging to log_dir/worker-N.log.
  static Result<LocalWorkers> Start(int count, const std::string& binary,
                                    const std::string& endpoint, const std::string& log_dir,
                                    std::vector<std::string> extra_args = {});
  ~LocalWorkers();  // Stops them: SIGTERM, then SIGKILL after a grace period.
  LocalWorkers(LocalWorkers&& other) noexcept;
  LocalWorkers& operator=(LocalWorkers&&) = delete;
  LocalWorkers(const LocalWorkers&) = delete;

  // Restarts workers that exited. Returns how many were restarted.
  int Reap();
  // Waits up to `seconds` for all to exit by themselves (after a Goodbye), then stops the rest.
  void Wait(double seconds);
  const std::vector<pid_t>& pids() const { return pids_; }

 private:
  LocalWorkers(std::string binary, std::string endpoint, std::string log_dir,
               std::vector<std::string> extra_args)
      : binary_(std::move(binary)),
        endpoint_(std::move(endpoint)),
        log_dir_(std::move(log_dir)),
        extra_args_(std::move(extra_args)) {}
  Result<pid_t> Spawn(std::size_t index) const;
  void StopAll();

  std::string binary_;
  std::string endpoint_;
  std::string log_dir_;
  std::vector<std::string> extra_args_;
  std::vector<pid_t> pids_;  // 0 once reaped.
};

// The ribo-worker binary beside this program (installed) or in the build tree's worker/.
std::string DefaultWorkerBinary();

}  // namespace ribo
