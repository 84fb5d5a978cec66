// Formatting and pacing of the progress line.
#include "master/sweep/progress_line.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>

namespace ribo {

ProgressLine::ProgressLine(bool enabled)
    : enabled_(enabled), terminal_(isatty(STDERR_FILENO) != 0) {}

std::string ProgressLine::Format(const SweepProgress& p, std::size_t workers,
                                 double evaluations_per_s, double seconds_left,
                                 std::string_view waiting) {
  std::string active;
  constexpr std::size_t kShown = 6;
  for (std::size_t i = 0; i < p.active.size() && i < kShown; ++i) {
    active += (i ? " " : "") + std::string("r") + std::to_string(p.active[i].first) + ":g" +
              std::to_string(p.active[i].second);
  }
  if (p.active.size() > kShown) active += " +" + std::to_string(p.active.size() - kShown);
  char best[32] = "-";
  if (p.best_fitness) std::snprintf(best, sizeof(best), "%.3f", *p.best_fitness);
  char left[32] = "?";
  if (std::isfinite(seconds_left) && seconds_left >= 0) {
    const auto s = static_cast<long long>(seconds_left);
    std::snprintf(left, sizeof(left), "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
  }
  char line[512];
  std::snprintf(line, sizeof(line),
                "runs %u/%u [%s] | %.1f eval/s | %zu workers | best %s | left %s", p.runs_done,
                p.runs_total, active.empty() ? "-" : active.c_str(), evaluations_per_s, workers,
                best, left);
  if (waiting.empty()) return line;
  return std::string(line) + " | " + std::string(waiting);
}

void ProgressLine::Update(const SweepProgress& progress, std::size_t workers,
                          std::string_view waiting) {
  if (!enabled_) return;
  const auto now = Clock::now();
  if (!started_) {
    started_ = true;
    start_ = now;
    start_generations_ = progress.generations_done;
  }
  window_.emplace_back(now, progress.evaluations);
  while (window_.size() > 2 && now - window_.front().first > std::chrono::seconds(10))
    window_.pop_front();
  const auto period = terminal_ ? std::chrono::milliseconds(500) : std::chrono::milliseconds(30000);
  if (drawn_ && now - last_draw_ < period) return;
  last_draw_ = now;

  const double span = std::chrono::duration<double>(now - window_.front().first).count();
  const double rate =
      span > 0 ? static_cast<double>(progress.evaluations - window_.front().second) / span : 0.0;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const std::uint64_t done_here = progress.generations_done - start_generations_;
  const double left =
      done_here > 0
          ? elapsed / static_cast<double>(done_here) *
                static_cast<double>(progress.generations_total - progress.generations_done)
          : NAN;
  const std::string text = Format(progress, workers, rate, left, waiting);
  if (terminal_) {
    std::fprintf(stderr, "\r\033[K%s", text.c_str());
  } else {
    std::fprintf(stderr, "%s\n", text.c_str());
  }
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressLine::Finish() const {
  if (enabled_ && terminal_ && drawn_) std::fprintf(stderr, "\n");
}

}  // namespace ribo
