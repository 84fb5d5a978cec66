// Which endpoints a master may listen on without CURVE keys: those only this machine reaches.
#pragma once

#include <string>
#include <string_view>

#include "common/util/result.h"

namespace ribo {

// Whether only processes on this machine can connect to a socket bound at `endpoint`: tcp on
// 127.0.0.0/8, ::1, localhost or the interface lo; ipc; inproc.
bool IsLoopbackEndpoint(std::string_view endpoint);

// `endpoint` as libzmq can bind it: a tcp host that is a name (localhost, a host name) becomes
// the numeric address it resolves to here; "*", addresses and interface names stay. Other
// transports are returned unchanged. Fails, saying why, on a tcp endpoint without a port or a
// host this machine cannot resolve.
Result<std::string> ResolveBindEndpoint(const std::string& endpoint);

// An empty string when a master may bind `endpoint`, else the message refusing it. Without keys
// only loopback endpoints are allowed, unless `insecure` (--insecure-bind).
std::string BindRefusal(std::string_view endpoint, bool curve, bool insecure);

}  // namespace ribo
