// Conversion between the NEAT schema (proto/ribo/v1/neat.proto) and the NEAT core's structs:
// the configuration, and the whole state of a run for saving and restoring it.
#pragma once

#include "common/util/result.h"
#include "master/neat/neat.h"
#include "master/neat/neat_config.h"
#include "ribo/v1/neat.pb.h"

namespace ribo {

namespace pb = ::ribo::v1;

// Unset fields take their schema defaults; the result is validated (ValidateNeatConfig).
Result<NeatConfig> NeatConfigFromProto(const pb::NeatConfig& message);
pb::NeatConfig NeatConfigToProto(const NeatConfig& config);

// The run's config and state in one message.
pb::RunState SaveRun(const Neat& run);
// The same into `out` (cleared first), which may live on an arena.
void SaveRun(const Neat& run, pb::RunState* out);

// The run a message saved, continuing exactly where it was. Fails, naming the field, on a
// malformed message, and on a state Neat::Restore refuses.
Result<Neat> RestoreRun(const pb::RunState& message);

}  // namespace ribo
