// Robots evolution produced, for the evaluation benchmarks: read from a sweep directory's
// checkpoints (the population each run holds: the one bred after its last generation). The
// files the repository ships (bench/robots/) are read by ReadRecordedRobots
// (common/proto/message_io.h).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/proto/message_io.h"
#include "common/util/result.h"
#include "ribo/v1/ribo.pb.h"
#include "worker/sim/evaluate.h"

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

// `sample` robots of each treatment (0, or at least as many as it has: all), drawn by `seed`
// and kept in their order; treatments in the order of their names.
::ribo::v1::RecordedRobots SampleRobots(const ::ribo::v1::RecordedRobots& robots,
                                        std::uint32_t sample, std::uint64_t seed);

// The request a worker would evaluate for `robot`; an error names the robot (treatment, run,
// individual).
Result<EvaluationRequest> RecordedRequest(const ::ribo::v1::RecordedRobot& robot);

}  // namespace ribo
