// Error kinds to exit statuses.
#include "common/cli/exit_status.h"

#include <CLI/CLI.hpp>
#include <cstdio>

namespace ribo {

int ExitStatusOf(const Error& error) {
  switch (error.kind) {
    case ErrorKind::kInvalidInput:
      return kExitBadInput;
    case ErrorKind::kFailed:
      return kExitFailed;
  }
  return kExitFailed;
}

int ReportError(std::string_view tool, const Error& error) {
  std::fprintf(stderr, "%.*s: %s\n", static_cast<int>(tool.size()), tool.data(),
               error.message.c_str());
  return ExitStatusOf(error);
}

int ExitForParseError(const CLI::App& app, const CLI::ParseError& error, std::string_view tool) {
  if (error.get_exit_code() == static_cast<int>(CLI::ExitCodes::Success)) {
    (void)app.exit(error);  // The help or the version.
    return kExitDone;
  }
  return ReportError(tool, Error{error.what()});
}

}  // namespace ribo
