// The stop flag and the signal that set it, written only by the handler.
#include "common/cli/stop_signal.h"

#include <csignal>

#include "common/cli/exit_status.h"

namespace ribo {
namespace {

std::atomic<bool> stop_requested{false};
std::atomic<int> first_signal{0};

extern "C" void RequestStop(int signal) {
  int none = 0;
  first_signal.compare_exchange_strong(none, signal);
  stop_requested = true;
}

}  // namespace

void InstallStopHandlers() {
  std::signal(SIGTERM, RequestStop);
  std::signal(SIGINT, RequestStop);
}

const std::atomic<bool>& StopRequested() { return stop_requested; }

int StoppedExitStatus() {
  return first_signal.load() == SIGTERM ? kExitTerminated : kExitInterrupted;
}

}  // namespace ribo
