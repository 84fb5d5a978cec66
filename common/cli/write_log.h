// WriteLog: how a shell writes the lines its pure core returned (LogLine): through spdlog's
// default logger, each at its level. Header-only, for the shells that link spdlog.
#pragma once

#include <spdlog/spdlog.h>

#include <vector>

#include "common/util/log_line.h"

namespace ribo {

inline void WriteLog(const std::vector<LogLine>& lines) {
  for (const LogLine& line : lines) {
    switch (line.level) {
      case LogLevel::kDebug:
        spdlog::debug("{}", line.text);
        break;
      case LogLevel::kInfo:
        spdlog::info("{}", line.text);
        break;
      case LogLevel::kWarn:
        spdlog::warn("{}", line.text);
        break;
      case LogLevel::kError:
        spdlog::error("{}", line.text);
        break;
    }
  }
}

}  // namespace ribo
