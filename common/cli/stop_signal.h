// SIGINT and SIGTERM ask a long-running command (a sweep, a rescore, a serving worker) to stop
// at its next safe point. The exit status then names the signal as shells, Slurm and Kubernetes
// read it: 128 + its number, 130 for SIGINT and 143 for SIGTERM.
#pragma once

#include <atomic>

namespace ribo {

// Installs the handlers for SIGINT and SIGTERM, once per process.
void InstallStopHandlers();

// Set from the first of the two signals on.
const std::atomic<bool>& StopRequested();

// 128 + the first stop signal received: kExitInterrupted or kExitTerminated.
int StoppedExitStatus();

}  // namespace ribo
