// Envelope encoding and decoding.
#include "common/net/envelope.h"

namespace ribo {

std::string EncodeEnvelope(::ribo::v1::Envelope& envelope) {
  envelope.set_protocol_version(kProtocolVersion);
  return envelope.SerializeAsString();
}

std::optional<std::string> DecodeEnvelopeInto(std::string_view bytes,
                                              ::ribo::v1::Envelope* envelope) {
  if (!envelope->ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    return "malformed message of " + std::to_string(bytes.size()) + " bytes";
  }
  if (envelope->body_case() == ::ribo::v1::Envelope::BODY_NOT_SET) {
    return "message of " + std::to_string(bytes.size()) + " bytes has no body";
  }
  return std::nullopt;
}

Result<::ribo::v1::Envelope> DecodeEnvelope(std::string_view bytes) {
  ::ribo::v1::Envelope envelope;
  if (auto problem = DecodeEnvelopeInto(bytes, &envelope)) return Error{*problem};
  return envelope;
}

std::string BodyName(const ::ribo::v1::Envelope& envelope) {
  const auto* field =
      envelope.GetDescriptor()->FindFieldByNumber(static_cast<int>(envelope.body_case()));
  return field ? field->name() : "nothing";
}

}  // namespace ribo
