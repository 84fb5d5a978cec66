// Envelope encoding and decoding.
#include "common/net/envelope.h"

namespace ribo {

std::string EncodeEnvelope(::ribo::v1::Envelope& envelope) {
  envelope.set_protocol_version(kProtocolVersion);
  return envelope.SerializeAsString();
}

Status DecodeEnvelopeInto(std::string_view bytes, ::ribo::v1::Envelope* envelope) {
  if (bytes.size() > kMaxMessageBytes) {
    return Error{"message of " + std::to_string(bytes.size()) + " bytes is over the limit of " +
                 std::to_string(kMaxMessageBytes)};
  }
  if (!envelope->ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    return Error{"malformed message of " + std::to_string(bytes.size()) + " bytes"};
  }
  if (envelope->body_case() == ::ribo::v1::Envelope::BODY_NOT_SET) {
    return Error{"message of " + std::to_string(bytes.size()) + " bytes has no body"};
  }
  return Status::Ok();
}

Result<::ribo::v1::Envelope> DecodeEnvelope(std::string_view bytes) {
  ::ribo::v1::Envelope envelope;
  if (Status problem = DecodeEnvelopeInto(bytes, &envelope); !problem) return problem.failure();
  return envelope;
}

OutgoingJob ToOutgoing(const ::ribo::v1::EvaluationJob& job) {
  return OutgoingJob{job.key().run(), job.key().generation(), job.key().individual(),
                     job.SerializeAsString()};
}

namespace {
void AppendVarint(std::string& out, std::uint64_t value) {
  while (value >= 0x80) {
    out.push_back(static_cast<char>(value | 0x80));
    value >>= 7;
  }
  out.push_back(static_cast<char>(value));
}
}  // namespace

std::string EncodeJobEnvelope(std::string_view job, const std::string& sweep_id,
                              std::uint64_t epoch, std::uint32_t attempt) {
  ::ribo::v1::EvaluationJob stamp;
  stamp.set_sweep_id(sweep_id);
  stamp.set_epoch(epoch);
  stamp.set_attempt(attempt);
  const std::string stamp_bytes = stamp.SerializeAsString();
  // Envelope field 1 (protocol_version, varint) and field 6 (job, length-delimited).
  constexpr char kVersionTag = (1 << 3) | 0;
  constexpr char kJobTag = (6 << 3) | 2;
  std::string out;
  out.reserve(job.size() + stamp_bytes.size() + 16);
  out.push_back(kVersionTag);
  AppendVarint(out, kProtocolVersion);
  out.push_back(kJobTag);
  AppendVarint(out, job.size() + stamp_bytes.size());
  out.append(job);
  out.append(stamp_bytes);
  return out;
}

namespace {
google::protobuf::ArenaOptions WithBlock(char* block, std::size_t bytes) {
  google::protobuf::ArenaOptions options;
  options.initial_block = block;
  options.initial_block_size = bytes;
  return options;
}
}  // namespace

ReusableArena::ReusableArena()
    : block_(new char[kBlockBytes]), arena_(WithBlock(block_.get(), kBlockBytes)) {}

std::string BodyName(const ::ribo::v1::Envelope& envelope) {
  const auto* field =
      ::ribo::v1::Envelope::descriptor()->FindFieldByNumber(static_cast<int>(envelope.body_case()));
  return field ? field->name() : "nothing";
}

std::string SweepJobKey::Name() const {
  return std::to_string(run) + "/" + std::to_string(generation) + "/" + std::to_string(individual);
}

SweepJobKey KeyOf(const ::ribo::v1::JobKey& key) {
  return {key.run(), key.generation(), key.individual()};
}

}  // namespace ribo
