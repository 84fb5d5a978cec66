// Rate limits for log lines that peers can cause.
#include "common/util/log_limiter.h"

namespace ribo {

bool LogLimiter::Allow(std::string_view peer, Clock::time_point now, std::uint64_t* suppressed) {
  if (!started_ || now - window_start_ >= window_) {
    started_ = true;
    window_start_ = now;
    written_ = 0;
    per_peer_written_.clear();
  }
  bool allowed = written_ < total_;
  if (allowed) {
    auto it = per_peer_written_.find(peer);
    if (it == per_peer_written_.end()) {
      // At most `total_` peers can have written in a window, so the map stays that small.
      it = per_peer_written_.emplace(std::string(peer), 0).first;
    }
    allowed = it->second < per_peer_;
    if (allowed) ++it->second;
  }
  if (!allowed) {
    ++suppressed_;
    ++suppressed_total_;
    return false;
  }
  ++written_;
  *suppressed = suppressed_;
  suppressed_ = 0;
  return true;
}

std::string Printable(std::string_view text, std::size_t max_bytes) {
  std::string out;
  const std::size_t shown = text.size() > max_bytes ? max_bytes : text.size();
  out.reserve(shown + 3);
  for (std::size_t i = 0; i < shown; ++i) {
    const char c = text[i];
    out += (c >= 0x20 && c < 0x7f) ? c : '?';
  }
  if (shown < text.size()) out += "...";
  return out;
}

std::string LeftOutNote(std::uint64_t suppressed) {
  return suppressed ? " (" + std::to_string(suppressed) + " lines like it left out)" : "";
}

}  // namespace ribo
