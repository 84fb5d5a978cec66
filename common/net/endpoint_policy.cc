// Parsing of the host part of ZeroMQ endpoints.
#include "common/net/endpoint_policy.h"

#include <arpa/inet.h>
#include <net/if.h>
#include <netdb.h>
#include <sys/socket.h>

namespace ribo {

Result<std::string> ResolveBindEndpoint(const std::string& endpoint) {
  if (!endpoint.starts_with("tcp://")) return endpoint;
  const std::string address = endpoint.substr(6);
  const auto colon = address.rfind(':');
  if (colon == std::string::npos || colon + 1 == address.size())
    return Error{endpoint + ": a tcp endpoint needs a port (tcp://HOST:PORT, * for any)"};
  const std::string host = address.substr(0, colon);
  const std::string port = address.substr(colon + 1);
  if (host == "*" || (host.size() >= 2 && host.front() == '[')) return endpoint;
  unsigned char buffer[sizeof(in6_addr)];
  if (inet_pton(AF_INET, host.c_str(), buffer) == 1) return endpoint;
  if (if_nametoindex(host.c_str()) != 0) return endpoint;  // An interface: libzmq binds it.
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &found) != 0 || found == nullptr) {
    return Error{endpoint + ": " + host +
                 " is neither an address, an interface nor a name this machine resolves"};
  }
  char numeric[INET_ADDRSTRLEN] = {};
  const auto* ipv4 = reinterpret_cast<const sockaddr_in*>(found->ai_addr);
  inet_ntop(AF_INET, &ipv4->sin_addr, numeric, sizeof numeric);
  freeaddrinfo(found);
  return "tcp://" + std::string(numeric) + ":" + port;
}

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
