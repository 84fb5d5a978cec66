// Robots evolution produced, for the evaluation benchmarks: read from a sweep directory's
// checkpoints (the population each run holds: the one bred after its last generation), or from
// a RecordedRobots file the repository ships (deploy/bench/).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/util/result.h"
#include "ribo/v1/ribo.pb.h"

namespace ribo {

struct RecordOptions {
  std::vector<std::string> treatments;  // Empty: every treatment.
  std::uint32_t sample = 0;             // Robots per treatment, drawn by `seed`; 0: all.
  std::uint64_t seed = 1;
};

// The populations in DIR/state/run-*.pb with their treatments' ribbon and simulation from
// DIR/sweep.txtpb (the sweep's defaults merged under each treatment), sampled.
Result<::ribo::v1::RecordedRobots> RecordFromSweep(const std::string& dir,
                                                   const RecordOptions& options);

// Appends the robots of a RecordedRobots file (binary when its name ends in .pb, else text),
// and its source to the sources read before.
Status ReadRecordedRobots(const std::string& path, ::ribo::v1::RecordedRobots* robots);

}  // namespace ribo
