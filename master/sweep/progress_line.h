// ProgressLine: the one live line of a running sweep (runs done, generation of each active run,
// evaluations per second, workers, best fitness, time left), redrawn in place on a terminal and
// printed now and then otherwise.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <string>
#include <string_view>
#include <utility>

#include "master/sweep/sweep_core.h"

namespace ribo {

class ProgressLine {
 public:
  explicit ProgressLine(bool enabled);
  // Redraws if due: every 0.5 s on a terminal, every 30 s otherwise. `waiting` (may be empty)
  // says what holds the sweep back, for example jobs that wait for more workers.
  void Update(const SweepProgress& progress, std::size_t workers, std::string_view waiting = {});
  // Ends the line so that what follows starts on its own.
  void Finish() const;

  // The text of the line, for tests: pure.
  static std::string Format(const SweepProgress& progress, std::size_t workers,
                            double evaluations_per_s, double seconds_left,
                            std::string_view waiting = {});

 private:
  using Clock = std::chrono::steady_clock;
  bool enabled_;
  bool terminal_;
  bool drawn_ = false;
  Clock::time_point last_draw_;
  Clock::time_point start_ = Clock::now();
  std::uint64_t start_generations_ = 0;
  bool started_ = false;
  std::deque<std::pair<Clock::time_point, std::uint64_t>> window_;  // (time, evaluations).
};

}  // namespace ribo
