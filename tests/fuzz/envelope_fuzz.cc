// libFuzzer target: bytes from a peer as the master and the worker read them. An envelope is
// decoded; a job in it becomes an evaluation request and, when valid, its fold pattern and motor
// drives.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/net/envelope.h"
#include "worker/job/evaluate_job.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  ribo::Result<ribo::v1::Envelope> envelope = ribo::DecodeEnvelope(bytes);
  if (!envelope || !envelope->has_job()) return 0;
  ribo::Result<ribo::EvaluationRequest> request = ribo::RequestFromJob(envelope->job());
  if (request) (void)ribo::ResolveRobot(*request);
  return 0;
}
