// libFuzzer target: a job message (as a worker is sent it, without the envelope) turned into an
// evaluation request, its fold pattern resolved and the ribbon folded; no simulation.
#include <cstddef>
#include <cstdint>

#include "worker/job/evaluate_job.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ribo::v1::EvaluationJob job;
  if (!job.ParseFromArray(data, static_cast<int>(size))) return 0;
  (void)ribo::FoldJob(job);
  return 0;
}
