// fork/exec with everything the child needs prepared before the fork.
#include "common/ops/child_process.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>

namespace ribo {

Result<pid_t> StartChild(const ChildSpec& spec) {
  if (spec.argv.empty()) return Error{"a child process needs a program"};
  std::vector<char*> argv;
  argv.reserve(spec.argv.size() + 1);
  for (const std::string& a : spec.argv) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const std::string cannot_run = "cannot run " + spec.argv[0] + "\n";
  const int output_flags = O_WRONLY | O_CREAT | O_CLOEXEC | (spec.append ? O_APPEND : O_TRUNC);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) return Failure("cannot start " + spec.argv[0] + ": " + std::strerror(errno));
  if (pid > 0) return pid;
  // The child.
  if (spec.ends_with_parent) {
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(1);  // The parent ended before prctl took effect.
  }
  const int input = spec.input >= 0 ? spec.input : open("/dev/null", O_RDONLY | O_CLOEXEC);
  if (input >= 0 && input != 0) dup2(input, 0);
  if (!spec.output.empty()) {
    const int out = open(spec.output.c_str(), output_flags, 0644);
    if (out >= 0) {
      dup2(out, 1);
      dup2(out, 2);
    }
  }
  if (!spec.directory.empty() && chdir(spec.directory.c_str()) != 0) _exit(126);
  execvp(argv[0], argv.data());
  (void)!write(2, cannot_run.data(), cannot_run.size());
  _exit(kCannotRun);
}

int WaitChild(pid_t pid) noexcept {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace ribo
