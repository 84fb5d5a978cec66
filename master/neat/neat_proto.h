// Conversion between the NEAT schema (proto/ribo/v1/neat.proto) and the NEAT core's structs:
// the configuration, and the whole state of a run for saving and restoring it.
#pragma once

#include "common/util/result.h"
#include "master/neat/neat.h"
#include "master/neat/neat_config.h"
#include "ribo/v1/neat.pb.h"

namespace ribo {

// Unset fields take their schema defaults; the result is validated (ValidateNeatConfig).
Result<NeatConfig> NeatConfigFromProto(const ::ribo::v1::NeatConfig& message);
::ribo::v1::NeatConfig NeatConfigToProto(const NeatConfig& config);

// The run's config and state in one message.
::ribo::v1::RunState SaveRun(const Neat& run);
// The same into `out` (cleared first), which may live on an arena.
void SaveRun(const Neat& run, ::ribo::v1::RunState* out);

// The run a message saved, continuing exactly where it was. Fails, naming the field, on a
// malformed message, and on a state Neat::Restore refuses.
Result<Neat> RestoreRun(const ::ribo::v1::RunState& message);

}  // namespace ribo
