// Running the project's real binaries from tests: arguments in, exit status and output back.
#pragma once

#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace ribo::testing {

struct ProcessResult {
  int exit_code = -1;  // -1 when killed by a signal or timed out.
  int signal = 0;      // The signal that ended it, if any.
  bool timed_out = false;
  std::string out;
  std::string err;
};

// Runs `argv` (argv[0] is a path) with stdin closed, waits at most `timeout`, then kills it.
ProcessResult RunProcess(const std::vector<std::string>& argv,
                         std::chrono::milliseconds timeout = std::chrono::seconds(60));

// A process running in the background, its output going to a file; killed if still running
// when destroyed.
class ChildProcess {
 public:
  // Starts `argv` with stdin closed and stdout and stderr appended to `log_path`.
  ChildProcess(const std::vector<std::string>& argv, const std::string& log_path);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  int pid() const { return pid_; }
  void Kill(int signal);
  // Waits for the process to end; its exit code, or -1 on a signal or after `timeout`.
  int Wait(std::chrono::milliseconds timeout);
  bool running();

 private:
  int pid_ = -1;
  bool reaped_ = false;
  int status_ = 0;
};

// Polls `condition` every 20 ms until it holds or `timeout` passes; returns whether it held.
bool WaitFor(const std::function<bool()>& condition, std::chrono::milliseconds timeout);

// The whole contents of a file, or "" when it cannot be read.
std::string ReadWholeFile(const std::string& path);

// Path of a binary built by this project, e.g. BinaryPath("worker/ribo-worker").
std::string BinaryPath(const std::string& relative);

// A fresh empty directory under the system temp dir, removed by the destructor.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  // Writes `contents` to path()/name and returns the full path.
  std::string Write(const std::string& name, const std::string& contents) const;

 private:
  std::string path_;
};

}  // namespace ribo::testing
