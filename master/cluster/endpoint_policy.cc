// Parsing of the host part of ZeroMQ endpoints.
#include "master/cluster/endpoint_policy.h"

namespace ribo {

bool IsLoopbackEndpoint(std::string_view endpoint) {
  if (endpoint.starts_with("ipc://") || endpoint.starts_with("inproc://")) return true;
  if (!endpoint.starts_with("tcp://")) return false;
  std::string_view address = endpoint.substr(6);
  // The host is everything before the last ':' (the port); IPv6 hosts are bracketed.
  const auto colon = address.rfind(':');
  if (colon == std::string_view::npos) return false;
  std::string_view host = address.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  }
  if (host == "localhost" || host == "lo" || host == "::1") return true;
  // 127.0.0.0/8, written as four decimal numbers.
  if (!host.starts_with("127.")) return false;
  int parts = 0;
  std::size_t start = 0;
  while (start <= host.size()) {
    std::size_t end = host.find('.', start);
    if (end == std::string_view::npos) end = host.size();
    const std::string_view part = host.substr(start, end - start);
    if (part.empty() || part.size() > 3 ||
        part.find_first_not_of("0123456789") != std::string_view::npos ||
        std::stoi(std::string(part)) > 255) {
      return false;
    }
    ++parts;
    start = end + 1;
  }
  return parts == 4;
}

std::string BindRefusal(std::string_view endpoint, bool curve, bool insecure) {
  if (curve || insecure || IsLoopbackEndpoint(endpoint)) return "";
  return "refusing to listen on " + std::string(endpoint) +
         " without keys: any machine that reaches it could join the sweep. Give "
         "--curve-secret and --authorized-keys (see docs/cluster.md), bind a loopback address, "
         "or give --insecure-bind on a network you trust";
}

}  // namespace ribo
