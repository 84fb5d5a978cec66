// The small sweep of the multi-process tests, and its result files as evaluated in this process:
// the reference every run with real binaries must equal bit for bit.
#pragma once

#include <map>
#include <string>

namespace ribo::testing {

// Two treatments x 2 runs and a self-avoiding one x 1 run, 6 generations of 16, 600 steps:
// seconds on two cores.
extern const char kSmallSweep[];

// Every result file of a sweep directory (not its state or endpoint), by relative path.
std::map<std::string, std::string> ResultFiles(const std::string& dir);

// kSmallSweep evaluated in this process, written as the master writes it (computed once).
const std::map<std::string, std::string>& ReferenceFiles();

// The number of checkpoints in DIR/state.
std::size_t Checkpoints(const std::string& dir);

}  // namespace ribo::testing
