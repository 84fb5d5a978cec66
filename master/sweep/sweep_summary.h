// The end of a sweep at the terminal: a line per treatment with its final best fitness over
// runs and, for runs that ended at 0, why (the fold check rejected every robot they made, or
// none of the robots it let through scored above 0). Pure.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "master/sweep/sweep_plan.h"
#include "ribo/v1/sweep.pb.h"

namespace ribo {

// summary.csv's numbers for each treatment: its runs with a final best in `final_best` (by run
// index), their mean and sample standard deviation (0 for fewer than two).
struct SummaryRow {
  const TreatmentPlan* treatment = nullptr;
  std::uint32_t runs_finished = 0;
  double mean = 0.0;
  double sd = 0.0;
};
std::vector<SummaryRow> SummaryRows(const SweepPlan& plan,
                                    const std::vector<std::optional<double>>& final_best);

// The lines, with summary.csv's numbers. `checkpoints` by run index (SweepPlan::runs); runs
// without one are counted as not started.
std::vector<std::string> SummaryLines(
    const SweepPlan& plan, const std::map<std::uint32_t, ::ribo::v1::RunCheckpoint>& checkpoints);

}  // namespace ribo
