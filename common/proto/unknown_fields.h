// Fields a message carries that this build's schema does not know, found anywhere inside it.
// A job with one comes from a build of another model: evaluating it while ignoring the field
// would compute this build's model and pass for the other's.
#pragma once

#include <google/protobuf/message.h>

#include <optional>
#include <string>

namespace ribo {

// "field 41 of ribo.v1.SimulationSpec" for the first unknown field, depth first in field order;
// nothing when every field is known.
std::optional<std::string> FirstUnknownField(const google::protobuf::Message& message);

}  // namespace ribo
