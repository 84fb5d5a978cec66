// LogLimiter: which lines of a flood to write. Peers can make a process log (malformed bytes,
// refused versions, faulty results); at most `per_peer` lines per peer and `total` lines in all
// are written per window, the rest counted, and the next line written says how many were left
// out. Pure: the caller passes the time.
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <string_view>

namespace ribo {

class LogLimiter {
 public:
  using Clock = std::chrono::steady_clock;

  LogLimiter(std::uint32_t per_peer, std::uint32_t total, Clock::duration window)
      : per_peer_(per_peer), total_(total), window_(window) {}

  // Whether to write a line about `peer` at `now`. When it is, `*suppressed` is the number of
  // lines left out (of every peer) since the last one written, for the line to say.
  bool Allow(std::string_view peer, Clock::time_point now, std::uint64_t* suppressed);

  std::uint64_t suppressed_total() const { return suppressed_total_; }

 private:
  std::uint32_t per_peer_;
  std::uint32_t total_;
  Clock::duration window_;
  Clock::time_point window_start_{};
  bool started_ = false;
  std::uint32_t written_ = 0;                                           // In this window.
  std::map<std::string, std::uint32_t, std::less<>> per_peer_written_;  // In this window.
  std::uint64_t suppressed_ = 0;  // Since the last line written.
  std::uint64_t suppressed_total_ = 0;
};

// What a rate-limited line adds when `suppressed` lines before it were left out: " (N lines
// like it left out)", or nothing.
std::string LeftOutNote(std::uint64_t suppressed);

// `text` for a log line: at most `max_bytes` of it, bytes outside printable ASCII as '?', and
// "..." when cut. Peer-supplied strings (host names, reasons) go through it.
std::string Printable(std::string_view text, std::size_t max_bytes = 64);

}  // namespace ribo
