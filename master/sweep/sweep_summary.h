// The end of a sweep at the terminal: a line per treatment with its final best fitness over
// runs and, for runs that ended at 0, why (the fold check rejected every robot they made, or
// none of the robots it let through scored above 0). Pure.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "master/sweep/sweep_plan.h"
#include "ribo/v1/sweep.pb.h"

namespace ribo {

// `checkpoints` by run index (SweepPlan::runs); runs without one are counted as not started.
std::vector<std::string> SummaryLines(
    const SweepPlan& plan, const std::map<std::uint32_t, ::ribo::v1::RunCheckpoint>& checkpoints);

}  // namespace ribo
