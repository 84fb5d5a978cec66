// Formatting and pacing of the progress display.
#include "master/sweep/progress_line.h"

#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/util/number_text.h"

namespace ribo {
namespace {

namespace pb = ::ribo::v1;

std::string TimeLeft(std::optional<double> seconds) {
  if (!seconds || !std::isfinite(*seconds) || *seconds < 0) return "estimating";
  const auto s = static_cast<long long>(*seconds);
  char text[32];
  std::snprintf(text, sizeof(text), "%lld:%02lld:%02lld", s / 3600, s / 60 % 60, s % 60);
  return text;
}

std::string Best(std::optional<double> fitness) {
  if (!fitness) return "-";
  char text[32];
  std::snprintf(text, sizeof(text), "%.3f", *fitness);
  return text;
}

// The terminal's width and height in characters; 80 x 24 when they cannot be read.
std::pair<std::size_t, std::size_t> TerminalSize() {
  winsize size{};
  if (ioctl(STDERR_FILENO, TIOCGWINSZ, &size) == 0 && size.ws_col > 0 && size.ws_row > 0)
    return {size.ws_col, size.ws_row};
  return {80, 24};
}

}  // namespace

std::atomic<int> ProgressLine::lines_on_screen_{0};

ProgressLine::ProgressLine(bool enabled)
    : enabled_(enabled), terminal_(isatty(STDERR_FILENO) != 0) {}

std::optional<double> ProgressLine::SecondsLeft(double seconds_since_first,
                                                std::uint64_t done_since_first,
                                                std::size_t active_runs, std::uint64_t left) {
  // Runs in progress finish their generations in waves; fewer than one a run says little.
  if (seconds_since_first < 10.0 || done_since_first == 0 ||
      done_since_first < static_cast<std::uint64_t>(active_runs))
    return std::nullopt;
  return seconds_since_first / static_cast<double>(done_since_first) * static_cast<double>(left);
}

std::string ProgressLine::Format(const SweepProgress& p, std::size_t workers,
                                 double evaluations_per_s, std::optional<double> seconds_left,
                                 std::string_view waiting) {
  std::string active;
  constexpr std::size_t kShown = 6;
  for (std::size_t i = 0; i < p.active.size() && i < kShown; ++i) {
    active += (i ? " " : "") + std::string("r") + std::to_string(p.active[i].first) + ":g" +
              std::to_string(p.active[i].second);
  }
  if (p.active.size() > kShown) active += " +" + std::to_string(p.active.size() - kShown);
  char line[512];
  std::snprintf(line, sizeof(line),
                "runs %u/%u [%s] | %.1f eval/s | %zu workers | best %s | left %s", p.runs_done,
                p.runs_total, active.empty() ? "-" : active.c_str(), evaluations_per_s, workers,
                Best(p.best_fitness).c_str(), TimeLeft(seconds_left).c_str());
  if (waiting.empty()) return line;
  return std::string(line) + " | " + std::string(waiting);
}

std::vector<std::string> ProgressLine::FormatBlock(const pb::LiveView& view, std::size_t workers,
                                                   double evaluations_per_s,
                                                   std::optional<double> seconds_left,
                                                   std::string_view waiting, std::size_t width,
                                                   std::size_t height) {
  std::size_t name_width = 3;  // "all"
  for (const pb::LiveTreatment& t : view.treatments())
    name_width = std::max(name_width, t.name().size());
  const auto padded = [name_width](const std::string& name) {
    return name + std::string(name_width - name.size() + 2, ' ');
  };
  // A treatment not done before one done, when the terminal cannot show them all: the block is
  // redrawn by moving up its lines, which a block taller than the terminal defeats.
  std::vector<const pb::LiveTreatment*> shown;
  for (const pb::LiveTreatment& t : view.treatments()) shown.push_back(&t);
  const std::size_t room = height > 3 ? height - 3 : 0;  // Beside the sweep's line and a spare.
  std::size_t hidden = 0;
  if (shown.size() > room + 1) {
    std::stable_partition(shown.begin(), shown.end(),
                          [](const pb::LiveTreatment* t) { return t->runs_done() < t->runs(); });
    hidden = shown.size() - room;
    shown.resize(room);
  }
  std::vector<std::string> lines;
  for (const pb::LiveTreatment* treatment : shown) {
    const pb::LiveTreatment& t = *treatment;
    const std::uint32_t running = t.runs_started() - t.runs_done();
    std::string runs =
        std::to_string(t.runs_done()) + "/" + std::to_string(t.runs()) + " runs done";
    if (running > 0) runs += ", " + std::to_string(running) + " running";
    runs.resize(std::max<std::size_t>(runs.size(), 28), ' ');
    lines.push_back(padded(t.name()) + runs + "  best " +
                    Best(t.has_best_fitness() ? std::optional(t.best_fitness()) : std::nullopt));
  }
  if (hidden > 0)
    lines.push_back("+" + Count(hidden, "more treatment") + ": ribo-master status DIR");
  char numbers[256];
  std::snprintf(numbers, sizeof(numbers), "%u/%u runs, %u/%u run-generations | %.1f eval/s | ",
                view.runs_done(), view.runs(), view.run_generations_done(), view.run_generations(),
                evaluations_per_s);
  std::string total =
      padded("all") + numbers + Count(workers, "worker") + " | left " + TimeLeft(seconds_left);
  if (!waiting.empty()) total += " | " + std::string(waiting);
  lines.push_back(total);
  for (std::string& line : lines) {
    if (line.size() >= width) line.resize(width > 1 ? width - 1 : 0);  // One row each.
  }
  return lines;
}

void ProgressLine::Erase() {
  const int lines = lines_on_screen_.exchange(0);
  if (lines <= 0) return;
  std::string clear = "\r";
  if (lines > 1) clear += "\033[" + std::to_string(lines - 1) + "A";
  std::fputs((clear + "\033[J").c_str(), stderr);
}

void ProgressLine::Draw(const std::vector<std::string>& lines) {
  Erase();
  std::string text;
  for (std::size_t i = 0; i < lines.size(); ++i) text += (i ? "\n" : "") + lines[i];
  std::fputs(text.c_str(), stderr);
  lines_on_screen_ = static_cast<int>(lines.size());
}

void ProgressLine::Update(const SweepProgress& progress, std::size_t workers,
                          std::string_view waiting, const std::function<pb::LiveView()>& view) {
  if (!enabled_) return;
  const auto now = Clock::now();
  if (!start_generations_) start_generations_ = progress.generations_done;  // A resume's.
  if (!first_done_ && progress.generations_done > *start_generations_)
    first_done_.emplace(now, progress.generations_done);
  window_.emplace_back(now, progress.evaluations);
  while (window_.size() > 2 && now - window_.front().first > std::chrono::seconds(10))
    window_.pop_front();
  const auto period = terminal_ ? std::chrono::milliseconds(500) : std::chrono::milliseconds(30000);
  const bool erased = terminal_ && drawn_ && lines_on_screen_ == 0;
  if (drawn_ && !erased && now - last_draw_ < period) return;
  Render(progress, workers, waiting, view, now);
}

void ProgressLine::Render(const SweepProgress& progress, std::size_t workers,
                          std::string_view waiting, const std::function<pb::LiveView()>& view,
                          Clock::time_point now) {
  last_draw_ = now;
  const double span =
      window_.empty() ? 0.0 : std::chrono::duration<double>(now - window_.front().first).count();
  const double rate =
      span > 0 ? static_cast<double>(progress.evaluations - window_.front().second) / span : 0.0;
  std::optional<double> left;
  if (first_done_) {
    left = SecondsLeft(std::chrono::duration<double>(now - first_done_->first).count(),
                       progress.generations_done - first_done_->second, progress.active.size(),
                       progress.generations_total - progress.generations_done);
  }
  if (terminal_) {
    const auto [width, height] = TerminalSize();
    Draw(FormatBlock(view(), workers, rate, left, waiting, width, height));
  } else {
    std::fprintf(stderr, "%s\n", Format(progress, workers, rate, left, waiting).c_str());
  }
  std::fflush(stderr);
  drawn_ = true;
}

void ProgressLine::Finish(const SweepProgress& progress, std::size_t workers,
                          const std::function<pb::LiveView()>& view) {
  if (!enabled_ || !terminal_ || !drawn_) return;
  // The sweep's last state, which stays on the screen; what follows starts below it.
  Render(progress, workers, {}, view, Clock::now());
  lines_on_screen_ = 0;
  std::fputs("\n", stderr);
}

}  // namespace ribo
