// RunRescore: the physics checks of a sweep run through workers, local or started elsewhere, as
// a sweep's jobs are (rescore_plan.h). Reads the sweep directory without its lock, so a running
// sweep can be checked; writes DIR/rescore/NAME.csv and, beside it, the settings it ran under.
// A check of every run costs (2 + seeds) evaluations a run: minutes, so a stopped rescore is
// run again rather than resumed.
#pragma once

#include <atomic>
#include <optional>
#include <string>

#include "common/util/result.h"
#include "master/sweep/rescore_plan.h"
#include "master/sweep/run_sweep.h"

namespace ribo {

struct RescoreRunOptions {
  SweepRunOptions workers;     // dir, and how workers are reached; the sweep's own fields unused.
  std::string name = "model";  // The output's name: DIR/rescore/NAME.csv.
  RescoreOptions rescore;
};

// The CSV written, or why not; nothing when stopped before the end.
Result<std::optional<std::string>> RunRescore(const RescoreRunOptions& options,
                                              const std::atomic<bool>& stop);

}  // namespace ribo
