// fork/exec of local workers.
#include "master/cluster/local_workers.h"

#include <spdlog/spdlog.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <thread>

#include "common/ops/child_process.h"
#include "common/util/beside_executable.h"

namespace ribo {

namespace fs = std::filesystem;

std::string DefaultWorkerBinary() {
  // Beside ribo-master when installed; in the build tree, worker/ beside master/.
  return FindBesideExecutable({"ribo-worker", "../worker/ribo-worker"})
      .value_or("ribo-worker");  // Found on PATH by execvp.
}

Result<LocalWorkers> LocalWorkers::Start(int count, const std::string& binary,
                                         const std::string& endpoint, const std::string& log_dir,
                                         std::vector<std::string> extra_args) {
  if (count > 0 && binary.find('/') != std::string::npos && access(binary.c_str(), X_OK) != 0) {
    return Error{binary + ": no worker binary there; give --worker-binary PATH"};
  }
  LocalWorkers workers(binary, endpoint, log_dir, std::move(extra_args));
  std::error_code error;
  fs::create_directories(log_dir, error);
  if (error) return Failure(log_dir + ": cannot create: " + error.message());
  for (int i = 0; i < count; ++i) {
    Result<pid_t> pid = workers.Spawn(static_cast<std::size_t>(i));
    if (!pid) return pid.failure();
    workers.pids_.push_back(*pid);
  }
  return workers;
}

LocalWorkers::LocalWorkers(LocalWorkers&& other) noexcept
    : binary_(std::move(other.binary_)),
      endpoint_(std::move(other.endpoint_)),
      log_dir_(std::move(other.log_dir_)),
      extra_args_(std::move(other.extra_args_)),
      pids_(std::move(other.pids_)) {
  other.pids_.clear();
}

LocalWorkers::~LocalWorkers() { StopAll(); }

Result<pid_t> LocalWorkers::Spawn(std::size_t index) const {
  std::vector<std::string> argv = {binary_, "--connect", endpoint_, "--exit-with-master"};
  argv.insert(argv.end(), extra_args_.begin(), extra_args_.end());
  ChildSpec worker;
  worker.argv = std::move(argv);
  worker.output = log_dir_ + "/worker-" + std::to_string(index) + ".log";
  worker.append = true;
  worker.ends_with_parent = true;
  Result<pid_t> pid = StartChild(worker);
  if (!pid) return pid.failure().Within("cannot start a worker: ");
  return *pid;
}

int LocalWorkers::Reap() {
  int restarted = 0;
  for (std::size_t i = 0; i < pids_.size(); ++i) {
    if (pids_[i] == 0) continue;
    int status = 0;
    if (waitpid(pids_[i], &status, WNOHANG) != pids_[i]) continue;
    const std::string how = WIFSIGNALED(status)
                                ? std::string("signal ") + std::to_string(WTERMSIG(status))
                                : std::string("exit ") + std::to_string(WEXITSTATUS(status));
    // It could not be run at all, or this master refused it (3); starting again won't help.
    if (WIFEXITED(status) && (WEXITSTATUS(status) == kCannotRun || WEXITSTATUS(status) == 3)) {
      spdlog::error("local worker {} (pid {}) ended ({}); see {}/worker-{}.log", i, pids_[i], how,
                    log_dir_, i);
      pids_[i] = 0;
      continue;
    }
    spdlog::warn("local worker {} (pid {}) ended ({}); starting another", i, pids_[i], how);
    Result<pid_t> pid = Spawn(i);
    pids_[i] = pid ? *pid : 0;
    if (pid) ++restarted;
  }
  return restarted;
}

void LocalWorkers::Wait(double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (;;) {
    bool running = false;
    for (pid_t& pid : pids_) {
      if (pid != 0 && waitpid(pid, nullptr, WNOHANG) == pid) pid = 0;
      running = running || pid != 0;
    }
    if (!running || std::chrono::steady_clock::now() > until) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  StopAll();
}

void LocalWorkers::StopAll() {
  for (pid_t pid : pids_) {
    if (pid != 0) kill(pid, SIGTERM);
  }
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  for (pid_t& pid : pids_) {
    while (pid != 0) {
      if (waitpid(pid, nullptr, WNOHANG) == pid) {
        pid = 0;
      } else if (std::chrono::steady_clock::now() > until) {
        kill(pid, SIGKILL);
        waitpid(pid, nullptr, 0);
        pid = 0;
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
  }
  pids_.clear();
}

}  // namespace ribo
