// JoinSweeps: several sweeps as one for a report (`ribo-master report DIR1 DIR2 ...`), so that
// every figure, test and claim sees their treatments side by side. Each treatment is named
// "SWEEP/TREATMENT" by its sweep's name; its runs and checkpoints are those of its own sweep,
// renumbered after the sweeps before it. A single sweep is returned as it is. Pure.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/util/result.h"
#include "master/sweep/sweep_plan.h"
#include "ribo/v1/sweep.pb.h"

namespace ribo {

struct SweepToJoin {
  std::string dir;  // Where it was read, for errors.
  SweepPlan plan;
  std::map<std::uint32_t, ::ribo::v1::RunCheckpoint> checkpoints;
};

struct JoinedSweeps {
  SweepPlan plan;
  std::map<std::uint32_t, ::ribo::v1::RunCheckpoint> checkpoints;
  // Each sweep's treatments' names begin with this in `plan` ("SWEEP/"; empty for one sweep), in
  // the order given.
  std::vector<std::string> prefixes;
};

// Refused, naming the directories: two sweeps of one name (the name qualifies the treatments),
// a sweep without a name, or sweeps of different generations (their runs' budgets differ, and a
// report compares runs at one budget).
Result<JoinedSweeps> JoinSweeps(std::vector<SweepToJoin> sweeps);

}  // namespace ribo
