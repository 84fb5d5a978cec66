// Starting and waiting for child processes: the one fork/exec of the programs (local workers,
// the report's tools, ffmpeg behind a video). Between fork and exec the child calls only
// async-signal-safe functions, since the parent has threads.
#pragma once

#include <sys/types.h>

#include <string>
#include <vector>

#include "common/util/result.h"

namespace ribo {

struct ChildSpec {
  std::vector<std::string> argv;  // argv[0] is looked up on PATH unless it holds a '/'.
  std::string directory;          // Empty: this process's.
  int input = -1;                 // A descriptor for its standard input; -1: /dev/null.
  std::string output;             // File for its standard output and error; empty: this one's.
  bool append = false;            // To `output`; else `output` is truncated.
  bool ends_with_parent = false;  // SIGTERM to it when this process ends (Linux).
};

// The exit status of a child that cannot be run: argv[0] not found, or not executable. It writes
// "cannot run PROGRAM" to its output first.
inline constexpr int kCannotRun = 127;

// Starts the child; the error says why fork failed. A child that cannot change to `directory`
// exits 126.
Result<pid_t> StartChild(const ChildSpec& spec);

// Waits for a child to end (through EINTR): its exit status, or -1 when a signal ended it or it
// is not this process's child.
int WaitChild(pid_t pid) noexcept;

}  // namespace ribo
