// The exit status of every ribo tool, decided here and nowhere else: 0 done, 1 a failure of
// what the tool depends on, 2 bad input (an option, a file, a value), 3 a worker the master
// refused, 4 a sweep `status` finds not done, 130 stopped by SIGINT and 143 by SIGTERM
// (common/cli/stop_signal.h).
#pragma once

#include <string_view>

#include "common/util/result.h"

namespace CLI {
class App;
class ParseError;
}  // namespace CLI

namespace ribo {

inline constexpr int kExitDone = 0;
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitRefused = 3;  // ribo-worker: the master refused it (protocol, keys).
inline constexpr int kExitNotDone = 4;  // ribo-master status: the sweep is not done yet.
// Stopped by a signal, 128 + its number; a sweep continues with `resume`.
inline constexpr int kExitInterrupted = 130;  // SIGINT.
inline constexpr int kExitTerminated = 143;   // SIGTERM.

int ExitStatusOf(const Error& error);

// Prints "tool: message" on stderr; returns ExitStatusOf(error).
int ReportError(std::string_view tool, const Error& error);

// A command line CLI11 stopped: --help and --version print what they ask for and give
// kExitDone; anything else is bad input, "tool: message" on one line and kExitBadInput.
int ExitForParseError(const CLI::App& app, const CLI::ParseError& error, std::string_view tool);

}  // namespace ribo
