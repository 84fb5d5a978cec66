// What the sweep's fitness cache knows a robot by, and how the master finds it from a genome:
// the genome decoded into its fold pattern (and with the co-evolved controller, its motors'
// drives) exactly as a worker would print it. Pure, so any number of threads may call it.
#pragma once

#include <string>
#include <vector>

#include "common/cppn/genome.h"
#include "common/ribbon/fold_pattern.h"
#include "common/sim/motor_drive.h"
#include "common/util/result.h"
#include "master/sweep/sweep_plan.h"

namespace ribo {

// The fold pattern, and with drives each motor's drive as the bits of its doubles after a mark
// that is never a fold character (the same folds with other phases are another robot).
std::string CacheKey(const FoldPattern& pattern, const std::vector<MotorDrive>* drives);

// The fold pattern of a key.
std::string PatternOfKey(const std::string& key);

// The key of the robot `genome` builds under `treatment`; for a genome that does not compile or
// lacks the ribbon's inputs and outputs (NEAT never breeds one), why not.
Result<std::string> CacheKeyOfGenome(const Genome& genome, const TreatmentPlan& treatment);

}  // namespace ribo
