// ProgressLine: a running sweep's progress at the terminal. On a terminal, a block redrawn in
// place: a line a treatment (runs done and running, its best so far) and a line for the sweep
// (run-generations, evaluations per second, workers, time left). Otherwise one line now and then
// (runs done, generation of each active run, evaluations per second, workers, best fitness, time
// left), which scripts and batch logs read.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "master/sweep/sweep_core.h"
#include "ribo/v1/live.pb.h"

namespace ribo {

class ProgressLine {
 public:
  explicit ProgressLine(bool enabled);
  // Redraws if due: every 0.5 s on a terminal, every 30 s otherwise. `waiting` (may be empty)
  // says what holds the sweep back, for example jobs that wait for more workers. `view` gives
  // the treatments' state for the terminal's block; it is called only when that is drawn.
  void Update(const SweepProgress& progress, std::size_t workers, std::string_view waiting,
              const std::function<::ribo::v1::LiveView()>& view);
  // On a terminal, draws the block of the sweep's last state once more and ends it, so that
  // what follows starts below it.
  void Finish(const SweepProgress& progress, std::size_t workers,
              const std::function<::ribo::v1::LiveView()>& view);

  // Clears the block drawn on the terminal, so that a log line can take its place; the next
  // Update draws it again below that line.
  static void Erase();

  // The time left, or nothing while it cannot be estimated yet: less than 10 s or fewer
  // run-generations than runs in progress since the first one this master finished. Pure.
  static std::optional<double> SecondsLeft(double seconds_since_first,
                                           std::uint64_t done_since_first, std::size_t active_runs,
                                           std::uint64_t left);

  // The text of the one line, for tests: pure.
  static std::string Format(const SweepProgress& progress, std::size_t workers,
                            double evaluations_per_s, std::optional<double> seconds_left,
                            std::string_view waiting = {});
  // The terminal's block, a line a treatment and the sweep's, each at most `width` characters,
  // and at most `height` - 1 lines: treatments beyond are counted on a line of their own, those
  // not done shown first. Pure.
  static std::vector<std::string> FormatBlock(const ::ribo::v1::LiveView& view, std::size_t workers,
                                              double evaluations_per_s,
                                              std::optional<double> seconds_left,
                                              std::string_view waiting, std::size_t width,
                                              std::size_t height);

 private:
  using Clock = std::chrono::steady_clock;
  void Render(const SweepProgress& progress, std::size_t workers, std::string_view waiting,
              const std::function<::ribo::v1::LiveView()>& view, Clock::time_point now);
  void Draw(const std::vector<std::string>& lines);

  bool enabled_;
  bool terminal_;
  bool drawn_ = false;
  Clock::time_point last_draw_;
  std::optional<std::uint64_t> start_generations_;  // Done when this master started.
  // When this master finished its first run-generation, and the sweep's count then.
  std::optional<std::pair<Clock::time_point, std::uint64_t>> first_done_;
  std::deque<std::pair<Clock::time_point, std::uint64_t>> window_;  // (time, evaluations).
  static std::atomic<int> lines_on_screen_;  // Of the block last drawn and not erased.
};

}  // namespace ribo
