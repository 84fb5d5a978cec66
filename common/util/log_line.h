// LogLine: a line a pure core asks its shell to log. The cores decide what to say and when
// (rate limits included); only the shells write, through spdlog.
#pragma once

#include <cstdint>
#include <string>

namespace ribo {

enum class LogLevel : std::uint8_t { kDebug, kInfo, kWarn, kError };

struct LogLine {
  LogLevel level = LogLevel::kInfo;
  std::string text;
  bool operator==(const LogLine&) const = default;
};

}  // namespace ribo
