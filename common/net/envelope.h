// Envelope framing: protocol messages to bytes and back, checked once where bytes arrive.
#pragma once

#include <google/protobuf/arena.h>

#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "common/util/result.h"
#include "ribo/v1/protocol.pb.h"

namespace ribo {

inline constexpr std::uint32_t kProtocolVersion = ::ribo::v1::PROTOCOL_VERSION_CURRENT;
// The model this build computes (ribo.v1.ModelVersion): a master and its workers must agree.
inline constexpr std::uint32_t kModelVersion = ::ribo::v1::MODEL_VERSION_CURRENT;

// The largest message either side accepts (ZMQ_MAXMSGSIZE on every socket, and checked again
// before parsing). A job of the largest ribbon with a large genome is a few tens of KB.
inline constexpr std::size_t kMaxMessageBytes = std::size_t{1} << 20;

// The most jobs a master gives one worker at once, whatever credit it asks for.
inline constexpr std::uint32_t kMaxCredit = 16;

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
Status DecodeEnvelopeInto(std::string_view bytes, ::ribo::v1::Envelope* envelope);

// A job of a sweep, as `ribo.v1.JobKey` names it: its run, and in that run its generation and
// individual. Ordered, for maps of jobs.
struct SweepJobKey {
  std::uint32_t run = 0;
  std::uint32_t generation = 0;
  std::uint32_t individual = 0;

  // NOLINTNEXTLINE(modernize-use-nullptr): clang-tidy 14 misreads the defaulted comparison.
  auto operator<=>(const SweepJobKey&) const = default;
  // "run/generation/individual", for logs.
  std::string Name() const;
};
SweepJobKey KeyOf(const ::ribo::v1::JobKey& key);

// A job ready to send, serialised once by whoever made it: the master re-sends it unchanged but
// for the fields that say to whom and when it is sent (see EncodeJobEnvelope).
struct OutgoingJob {
  std::uint32_t run = 0;  // The job's key, as inside `job`.
  std::uint32_t generation = 0;
  std::uint32_t individual = 0;
  std::string job;  // A serialised EvaluationJob without sweep id, epoch and attempt.
  // Two workers must give the same answer before it counts (--verify-share).
  bool verify = false;
};
OutgoingJob ToOutgoing(const ::ribo::v1::EvaluationJob& job);

// Whose answer a result the dispatcher passes on is.
struct ResultOrigin {
  std::string worker;     // The routing id of the worker that gave it.
  bool verified = false;  // Another worker gave the same answer.
};

// What became of a result: whether it cannot be true (a fitness that is not finite or beyond
// what the simulation can produce, a length or fold pattern other than the job's). A faulty
// result is dropped, and its job goes to another worker.
struct ResultVerdict {
  bool faulty = false;
  std::string reason;  // Why, when faulty.
};

// The bytes of an Envelope carrying `job` with the sweep id, epoch and attempt set. Protobuf
// merges concatenated messages, so these are appended to the job's bytes rather than the job
// parsed, changed and serialised again.
std::string EncodeJobEnvelope(std::string_view job, const std::string& sweep_id,
                              std::uint64_t epoch, std::uint32_t attempt);

// An arena for messages built or parsed over and over: its first block is its own and survives
// Reset(), so that reuse does not go back to malloc. Not movable, like the arena it holds.
class ReusableArena {
 public:
  ReusableArena();
  ReusableArena(const ReusableArena&) = delete;
  ReusableArena& operator=(const ReusableArena&) = delete;
  google::protobuf::Arena* get() { return &arena_; }
  void Reset() { arena_.Reset(); }

 private:
  static constexpr std::size_t kBlockBytes = std::size_t{64} * 1024;
  std::unique_ptr<char[]> block_;
  google::protobuf::Arena arena_;
};

// "hello", "job", ... for logs.
std::string BodyName(const ::ribo::v1::Envelope& envelope);

}  // namespace ribo
