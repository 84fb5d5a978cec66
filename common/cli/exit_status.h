// The exit status of every ribo tool, decided here and nowhere else: 0 done, 1 a failure of
// what the tool depends on, 2 bad input (an option, a file, a value), 3 a worker the master
// refused, 130 stopped by a signal.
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
inline constexpr int kExitRefused = 3;    // ribo-worker: the master refused it (protocol, keys).
inline constexpr int kExitStopped = 130;  // SIGINT or SIGTERM; a sweep continues with `resume`.

int ExitStatusOf(const Error& error);

// Prints "tool: message" on stderr; returns ExitStatusOf(error).
int ReportError(std::string_view tool, const Error& error);

// A command line CLI11 stopped: --help and --version print what they ask for and give
// kExitDone; anything else is bad input, "tool: message" on one line and kExitBadInput.
int ExitForParseError(const CLI::App& app, const CLI::ParseError& error, std::string_view tool);

}  // namespace ribo
