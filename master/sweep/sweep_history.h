// SweepHistory: each run's best fitness so far, generation by generation, as the master writes
// the generations; what the dashboard draws (ribo.v1.LiveView) and what the metrics give as each
// treatment's best. Pure: the loop feeds it checkpoints, nothing here reads a clock or a file.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "master/sweep/sweep_core.h"
#include "master/sweep/sweep_plan.h"
#include "ribo/v1/live.pb.h"
#include "ribo/v1/sweep.pb.h"

namespace ribo {

class SweepHistory {
 public:
  // `checkpoints` (keyed by the run's index in plan.runs) holds what was done before this master
  // started; a run the plan does not have is left out, and a run counts as far as the plan goes.
  SweepHistory(const SweepPlan& plan,
               const std::map<std::uint32_t, ::ribo::v1::RunCheckpoint>& checkpoints);

  // A generation written: the run's checkpoint after it.
  void See(std::uint32_t run, const ::ribo::v1::RunCheckpoint& checkpoint);

  // Each treatment's best fitness so far, for those with a generation written, by name.
  std::vector<std::pair<std::string, double>> BestByTreatment() const;

  // The dashboard's view: the plan's treatments in the sweep file's order, each with its curve
  // (one point a generation some run has written), and the sweep's progress from `now`.
  struct Live {
    std::uint64_t epoch = 0;
    SweepProgress progress;
    std::size_t workers = 0;
    std::size_t jobs_in_flight = 0;
  };
  ::ribo::v1::LiveView View(const Live& now) const;

 private:
  struct RunHistory {
    std::vector<double> best_so_far;  // One a generation written, in order.
    bool finished = false;
  };
  void Record(std::uint32_t run, const ::ribo::v1::RunCheckpoint& checkpoint);

  const SweepPlan& plan_;
  std::vector<RunHistory> runs_;  // Indexed as plan.runs.
};

}  // namespace ribo
