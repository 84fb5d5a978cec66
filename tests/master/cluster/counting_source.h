// A job source for the dispatcher's tests: `count` jobs keyed (0, 0, i), each marked for
// verification when `verify` is set; keeps what it accepts and whom it was told to quarantine.
#pragma once

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "master/cluster/dispatcher_core.h"

namespace ribo::testing {

class CountingSource : public JobSource {
 public:
  explicit CountingSource(std::uint32_t jobs) : count(jobs) {}
  std::optional<OutgoingJob> NextJob() override {
    if (next_ >= count) return std::nullopt;
    ::ribo::v1::EvaluationJob job;
    job.mutable_key()->set_individual(next_++);
    job.set_fold_pattern("..........");
    OutgoingJob outgoing = ToOutgoing(job);
    outgoing.verify = verify;
    return outgoing;
  }
  // A fitness that is not finite is impossible, as the sweep core says of it.
  ResultVerdict Accept(const ::ribo::v1::EvaluationResult& result,
                       const ResultOrigin& origin) override {
    if (!std::isfinite(result.fitness())) return {true, "fitness is not finite"};
    accepted.push_back(result);
    origins.push_back(origin);
    return {};
  }
  void Quarantined(const std::string& worker) override { quarantined.push_back(worker); }

  std::uint32_t count;  // Jobs to hand out in all; may grow.
  bool verify = false;  // Mark every job from now on for verification.
  std::vector<::ribo::v1::EvaluationResult> accepted;
  std::vector<ResultOrigin> origins;
  std::vector<std::string> quarantined;

 private:
  std::uint32_t next_ = 0;
};

}  // namespace ribo::testing
