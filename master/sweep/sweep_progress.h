// SweepProgress: how far a sweep has come, treatment by treatment, from its plan and the runs'
// checkpoints (SweepDir::LoadCheckpoints). Pure; `ribo-master status` prints it.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "master/sweep/sweep_plan.h"
#include "ribo/v1/sweep.pb.h"

namespace ribo {

struct TreatmentProgress {
  std::string name;
  std::uint32_t runs = 0;
  std::uint32_t runs_started = 0;   // With a checkpoint.
  std::uint32_t runs_finished = 0;  // Every generation done.
  std::uint64_t run_generations_done = 0;
  std::uint64_t run_generations = 0;  // runs x the sweep's generations.

  bool operator==(const TreatmentProgress&) const = default;
};

// One entry a treatment, in the sweep file's order, and a last one named "all" that sums them.
// `checkpoints` is keyed by the run's index in plan.runs; a checkpoint of a run the plan does
// not have, or with more generations than the plan, counts only as far as the plan goes.
std::vector<TreatmentProgress> SweepProgress(
    const SweepPlan& plan, const std::map<std::uint32_t, ::ribo::v1::RunCheckpoint>& checkpoints);

// The table `ribo-master status` prints: a header, a row a treatment, and the total.
std::string ProgressTable(const std::vector<TreatmentProgress>& progress);

}  // namespace ribo
