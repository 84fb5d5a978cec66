// fork/exec of local workers.
#include "master/cluster/local_workers.h"

#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <thread>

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
  const std::string log = log_dir_ + "/worker-" + std::to_string(index) + ".log";
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return Failure(std::string("cannot start a worker: ") + std::strerror(errno));
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(1);  // The master died before prctl took effect.
    const int in = open("/dev/null", O_RDONLY);
    const int out = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (in >= 0) dup2(in, 0);
    if (out >= 0) {
      dup2(out, 1);
      dup2(out, 2);
    }
    std::vector<const char*> argv = {binary_.c_str(), "--connect", endpoint_.c_str(),
                                     "--exit-with-master"};
    for (const std::string& arg : extra_args_) argv.push_back(arg.c_str());
    argv.push_back(nullptr);
    execvp(argv[0], const_cast<char* const*>(argv.data()));
    std::fprintf(stderr, "cannot run %s: %s\n", binary_.c_str(), std::strerror(errno));
    _exit(127);
  }
  return pid;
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
    // 127: it could not be run at all, and 3: refused by this master; starting again won't help.
    if (WIFEXITED(status) && (WEXITSTATUS(status) == 127 || WEXITSTATUS(status) == 3)) {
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
