// The file a `ribo-worker` command writes with --out.
#pragma once

#include <string>

#include "common/util/result.h"

namespace ribo {

// Writes `bytes` to `path`, or to stdout for "-". A failure names the --out value given.
Status WriteOutput(const std::string& path, const std::string& bytes);

}  // namespace ribo
