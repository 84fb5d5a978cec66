// The version line the programs print for --version: the release, the wire protocol and the
// model, both of which must match between a master and its workers.
#pragma once

#include <string>
#include <string_view>

#include "common/net/envelope.h"

#ifndef RIBO_VERSION
#error "RIBO_VERSION must be defined by the build (the project's version)"
#endif

namespace ribo {

inline std::string VersionLine(std::string_view program) {
  return std::string(program) + " " + RIBO_VERSION + " (protocol " +
         std::to_string(kProtocolVersion) + ", model " + std::to_string(kModelVersion) + ")";
}

}  // namespace ribo
