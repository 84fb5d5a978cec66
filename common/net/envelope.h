// Envelope framing: protocol messages to bytes and back, checked once where bytes arrive.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "common/util/result.h"
#include "ribo/v1/protocol.pb.h"

namespace ribo {

inline constexpr std::uint32_t kProtocolVersion = ::ribo::v1::PROTOCOL_VERSION_CURRENT;

// Serialises with this build's protocol version stamped in (into `envelope` itself, which
// spares a copy of a large body).
std::string EncodeEnvelope(::ribo::v1::Envelope& envelope);
inline std::string EncodeEnvelope(::ribo::v1::Envelope&& envelope) {
  return EncodeEnvelope(envelope);
}

// Parses bytes from a peer. Fails on bytes that are not an Envelope or carry no body. The
// version is not checked here: the receiver decides how to answer another version.
Result<::ribo::v1::Envelope> DecodeEnvelope(std::string_view bytes);

// The same, parsing into `envelope` (which may live on an arena, sparing allocations on hot
// paths). Returns the problem, or nothing when the bytes are a valid envelope.
std::optional<std::string> DecodeEnvelopeInto(std::string_view bytes,
                                              ::ribo::v1::Envelope* envelope);

// "hello", "job", ... for logs.
std::string BodyName(const ::ribo::v1::Envelope& envelope);

}  // namespace ribo
