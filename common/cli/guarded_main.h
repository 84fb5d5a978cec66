// The outermost layer of every ribo tool and benchmark: runs its Main and turns an exception
// that escaped it (allocation, sockets, protobuf: failures of third-party code; the tools report
// their own errors themselves) into one line on stderr named after the tool, and kExitFailed.
#pragma once

#include <cstdio>
#include <exception>

#include "common/cli/exit_status.h"

namespace ribo {

inline int GuardedMain(const char* tool, int (*main)(int, char**), int argc, char** argv) {
  try {
    return main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", tool, e.what());
    return kExitFailed;
  }
}

}  // namespace ribo
